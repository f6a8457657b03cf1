#!/usr/bin/env python3
"""Writes the outcome of a check that scripts/test runs outside catkin's run_tests as a JUnit
result file, so that count_test_results.py counts it with the others.

Usage: junit_result.py FILE SUITE CASE [--failure MESSAGE | --skipped REASON] [--output FILE]
--output: a file whose text (the check's log) goes into <system-out>.

A check's log is whatever its programs printed, terminal escape codes (colours, ESC [ ... m)
and other control characters included. XML 1.0 cannot hold those at all, not even as character
references, and ElementTree writes them through unchanged: the result file would not parse and
count as a failure of its own. So every text is made XML-safe first (xml_safe()): escape
sequences are removed, any other character XML cannot hold is written as \\xNN (\\uNNNN).
"""
import argparse
import pathlib
import re
import xml.etree.ElementTree as ElementTree

# ANSI/VT100 escape sequences: CSI (ESC [ parameters, intermediates, final byte), OSC
# (ESC ] ... BEL or ESC \), and the two-byte ESC sequences.
ESCAPE_SEQUENCE = re.compile(
    r"\x1b\[[0-?]*[ -/]*[@-~]|\x1b\][^\x07\x1b]*(?:\x07|\x1b\\)|\x1b[@-Z\\-_]")
# Characters outside XML 1.0's Char production (tab, newline and carriage return are allowed).
NOT_XML_CHAR = re.compile("[^\t\n\r\u0020-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")
KEPT_CHARS = 20000  # the end of a long log goes into <system-out>


def xml_safe(text):
    """text without terminal escape sequences, every character XML 1.0 cannot hold as \\xNN."""
    def visible(match):
        code = ord(match.group())
        return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"
    return NOT_XML_CHAR.sub(visible, ESCAPE_SEQUENCE.sub("", text))


def write_result(path, suite_name, case_name, failure=None, skipped=None, output=None):
    """Writes the JUnit file of one test case; failure, skipped and output are texts or None."""
    suite = ElementTree.Element("testsuite", name=suite_name, tests="1",
                                failures="1" if failure is not None else "0",
                                skipped="1" if skipped is not None else "0")
    case = ElementTree.SubElement(suite, "testcase", classname=suite_name, name=case_name)
    if failure is not None:
        ElementTree.SubElement(case, "failure", message=xml_safe(failure)).text = xml_safe(failure)
    if skipped is not None:
        ElementTree.SubElement(case, "skipped", message=xml_safe(skipped)).text = xml_safe(skipped)
    if output is not None:
        ElementTree.SubElement(case, "system-out").text = xml_safe(output)[-KEPT_CHARS:]
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    ElementTree.ElementTree(suite).write(path, encoding="utf-8", xml_declaration=True)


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
    output = pathlib.Path(args.output).read_text(errors="replace") if args.output else None
    write_result(args.file, args.suite, args.case, args.failure, args.skipped, output)


if __name__ == "__main__":
    main()
