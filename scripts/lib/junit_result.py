#!/usr/bin/env python3
"""Writes the outcome of a check that scripts/test runs outside catkin's run_tests as a JUnit
result file, so that count_test_results.py counts it with the others.

Usage: junit_result.py FILE SUITE CASE [--failure MESSAGE | --skipped REASON] [--output FILE]
--output: a file whose text (the check's log) goes into <system-out>.
"""
import argparse
import pathlib
import xml.etree.ElementTree as ElementTree


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("file")
    parser.add_argument("suite")
    parser.add_argument("case")
    verdict = parser.add_mutually_exclusive_group()
    verdict.add_argument("--failure")
    verdict.add_argument("--skipped")
    parser.add_argument("--output")
    args = parser.parse_args()

    suite = ElementTree.Element("testsuite", name=args.suite, tests="1",
                                failures="1" if args.failure is not None else "0",
                                skipped="1" if args.skipped is not None else "0")
    case = ElementTree.SubElement(suite, "testcase", classname=args.suite, name=args.case)
    if args.failure is not None:
        ElementTree.SubElement(case, "failure", message=args.failure).text = args.failure
    if args.skipped is not None:
        ElementTree.SubElement(case, "skipped", message=args.skipped).text = args.skipped
    if args.output:
        text = pathlib.Path(args.output).read_text(errors="replace")
        ElementTree.SubElement(case, "system-out").text = text[-20000:]
    path = pathlib.Path(args.file)
    path.parent.mkdir(parents=True, exist_ok=True)
    ElementTree.ElementTree(suite).write(path, encoding="utf-8", xml_declaration=True)


if __name__ == "__main__":
    main()
