#!/usr/bin/env python3
"""Checks that a launch file resolves in the current ROS environment, as roslaunch would start
it, without starting anything: check_launch.py PREFIX FILE [ARG:=VALUE ...]

The file (with the given arguments) must load (every included file, rosparam file and textfile
found), and every node must resolve to exactly one executable; a node of this package must come
from under PREFIX (e.g. the install space), and so must every file path that an argument, a
parameter or a node argument of the file names inside this package's share folder. Prints the
problems and exits 1, or prints a one-line summary and exits 0.
"""
import os
import sys

import rospkg
import roslaunch.config
import roslaunch.xmlloader
import roslib.packages

PACKAGE = "diff_drive_nav"


def executables(rospack, package, node_type):
    found = roslib.packages.find_node(package, node_type, rospack=rospack)
    return sorted({os.path.realpath(path) for path in found})


def main():
    prefix, launch_file, *args = sys.argv[1:]
    prefix = os.path.realpath(prefix)
    problems = []
    sys.argv = [sys.argv[0]] + args  # roslaunch's loader reads the arguments from argv
    try:
        config = roslaunch.config.load_config_default([launch_file], 11311, verbose=False)
    except Exception as error:  # RLException, ArgException, ResourceNotFound, ...
        print(f"{launch_file} {' '.join(args)}: does not load: {error}")
        return 1
    rospack = rospkg.RosPack()
    share = os.path.realpath(rospack.get_path(PACKAGE))
    if not share.startswith(prefix + os.sep):
        problems.append(f"{PACKAGE} is found at {share}, not under {prefix}")
    for node in config.nodes:
        found = executables(rospack, node.package, node.type)
        name = f"node {node.name} ({node.package}/{node.type})"
        # This package's nodes must be unique (roslaunch would pick one of several silently);
        # Debian installs some others twice (/usr/bin/rviz and /usr/lib/rviz/rviz).
        if not found or (node.package == PACKAGE and len(found) != 1):
            problems.append(f"{name}: {len(found)} executables found: {found}")
        elif node.package == PACKAGE and not found[0].startswith(prefix + os.sep):
            problems.append(f"{name}: {found[0]} is not under {prefix}")
        for word in node.args.split():
            if word.startswith(share) and not os.path.exists(word):
                problems.append(f"{name}: argument {word} does not exist")
    for param in config.params.values():
        value = param.value
        if isinstance(value, str) and value.startswith(share) and not os.path.exists(value):
            problems.append(f"parameter {param.key} = {value}: no such file")
    for problem in problems:
        print(f"{launch_file} {' '.join(args)}: {problem}")
    if not problems:
        print(f"{os.path.basename(launch_file)} {' '.join(args)}: {len(config.nodes)} nodes "
              f"resolve under {prefix}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
