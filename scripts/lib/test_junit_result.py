#!/usr/bin/env python3
"""Tests of junit_result.py: a check's log with terminal escape codes and other control
characters still makes a result file that parses, with the readable text kept.

Run by scripts/test as the check junit_result."""
import pathlib
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ElementTree

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import junit_result  # noqa: E402

COLOURED = "\x1b[31mFAILED\x1b[0m: the wheels moved\x1b[K"


class JunitResultTest(unittest.TestCase):
    def write_and_parse(self, **texts):
        with tempfile.TemporaryDirectory() as folder:
            path = pathlib.Path(folder) / "scripts" / "check.xml"
            junit_result.write_result(path, "scripts", "check", **texts)
            return ElementTree.parse(path).getroot()

    def test_escape_codes_are_removed_from_the_log_and_the_failure(self):
        root = self.write_and_parse(failure=COLOURED, output=f"line 1\n{COLOURED}\n")
        failure = root.find("testcase/failure")
        self.assertEqual(failure.get("message"), "FAILED: the wheels moved")
        self.assertEqual(failure.text, "FAILED: the wheels moved")
        self.assertEqual(root.find("testcase/system-out").text,
                         "line 1\nFAILED: the wheels moved\n")
        self.assertEqual(root.get("failures"), "1")

    def test_other_control_characters_are_written_visibly(self):
        root = self.write_and_parse(skipped="no \x00port\x07", output="a\x08b\x1bc\tok\r\n\ufffe")
        self.assertEqual(root.find("testcase/skipped").get("message"), "no \\x00port\\x07")
        self.assertEqual(root.find("testcase/system-out").text, "a\\x08b\\x1bc\tok\n\\ufffe")

    def test_text_xml_can_hold_is_kept_as_it_is(self):
        text = "résumé <tag> & \"quotes\" \u2713 \U0001f600\n"
        self.assertEqual(junit_result.xml_safe(text), text)
        root = self.write_and_parse(output=text)
        self.assertEqual(root.find("testcase/system-out").text, text)

    def test_a_long_log_keeps_its_end(self):
        root = self.write_and_parse(output="x" * 30000 + "the end")
        out = root.find("testcase/system-out").text
        self.assertEqual(len(out), junit_result.KEPT_CHARS)
        self.assertTrue(out.endswith("the end"))


if __name__ == "__main__":
    unittest.main()
