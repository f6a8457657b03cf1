#!/usr/bin/env python3
"""Counts the test cases in catkin's JUnit result files and prints "N passed, M failed".

Usage: count_test_results.py RESULTS_DIR [NAME=FAILED ...]
Each <testcase> is one test; it failed when it holds a <failure> or <error>. A result file that
is not valid XML counts as one failure, and so does finding no test at all. Each NAME=FAILED
(the lint checks run before the build: catkin_lint, clang-format) counts as one more test
case, failed when FAILED is 1. Exit status 0 only when nothing failed.
"""
import pathlib
import sys
import xml.etree.ElementTree as ElementTree


def count(results_dir):
    passed, failed, failures = 0, 0, []
    for path in sorted(pathlib.Path(results_dir).rglob("*.xml")):
        try:
            root = ElementTree.parse(path).getroot()
        except ElementTree.ParseError as error:
            failed += 1
            failures.append(f"{path.name}: unreadable result file ({error})")
            continue
        for case in root.iter("testcase"):
            broken = case.find("failure") is not None or case.find("error") is not None
            name = f"{path.stem}: {case.get('classname', '')}.{case.get('name', '')}"
            if broken:
                failed += 1
                failures.append(name)
            elif case.find("skipped") is None:
                passed += 1
    return passed, failed, failures


def main():
    results_dir, checks = sys.argv[1], sys.argv[2:]
    passed, failed, failures = count(results_dir)
    for check in checks:
        name, _, check_failed = check.rpartition("=")
        if int(check_failed):
            failed += 1
            failures.append(name)
        else:
            passed += 1
    if passed + failed <= len(checks):
        failed += 1
        failures.append(f"no test results under {results_dir}")
    for failure in failures:
        print(f"FAILED {failure}")
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
