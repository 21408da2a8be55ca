#!/usr/bin/python3
"""Runs one Python unittest file and writes its results as JUnit XML.

usage: junit_runner.py TEST_FILE.py RESULT.xml

The file's directory and the repository's scripts/ folder are put on sys.path
first, so tests import the project's Python modules (scripts/study, …) as a
user's run would. Every test case becomes a <testcase>, with <failure> or
<error> carrying the traceback; a file that cannot be imported is one failed
case naming the import error. Exit status: 0 when every case passed, 1 otherwise.
"""
import os
import sys
import time
import traceback
import unittest
import xml.etree.ElementTree as ET


class _Recorder(unittest.TextTestResult):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.cases = []  # (test id, seconds, kind or None, text)
        self._t0 = 0.0

    def startTest(self, test):
        self._t0 = time.monotonic()
        super().startTest(test)

    def _add(self, test, kind, text):
        self.cases.append((test.id(), time.monotonic() - self._t0, kind, text))

    def addSuccess(self, test):
        super().addSuccess(test)
        self._add(test, None, "")

    def addFailure(self, test, err):
        super().addFailure(test, err)
        self._add(test, "failure", self._exc_info_to_string(err, test))

    def addError(self, test, err):
        super().addError(test, err)
        self._add(test, "error", self._exc_info_to_string(err, test))

    def addSkip(self, test, reason):
        super().addSkip(test, reason)
        self._add(test, "skipped", reason)

    def addSubTest(self, test, subtest, err):
        super().addSubTest(test, subtest, err)
        if err is not None:
            kind = "failure" if issubclass(err[0], test.failureException) else "error"
            self._add(subtest, kind, self._exc_info_to_string(err, test))


def write_xml(path, suite_name, cases):
    root = ET.Element("testsuite", name=suite_name, tests=str(len(cases)),
                      failures=str(sum(c[2] == "failure" for c in cases)),
                      errors=str(sum(c[2] == "error" for c in cases)),
                      skipped=str(sum(c[2] == "skipped" for c in cases)))
    for test_id, seconds, kind, text in cases:
        cls, _, name = test_id.rpartition(".")
        tc = ET.SubElement(root, "testcase", classname=cls, name=name, time="%.3f" % seconds)
        if kind:
            first = text.strip().splitlines()[-1] if text.strip() else kind
            el = ET.SubElement(tc, kind, message=first[:500])
            el.text = text
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: junit_runner.py TEST_FILE.py RESULT.xml")
    test_file, result = os.path.abspath(sys.argv[1]), sys.argv[2]
    here = os.path.dirname(test_file)
    repo = os.path.dirname(os.path.dirname(here))
    sys.path[:0] = [here, os.path.join(repo, "scripts")]
    name = os.path.splitext(os.path.basename(test_file))[0]
    try:
        suite = unittest.defaultTestLoader.discover(here, pattern=os.path.basename(test_file))
        # discover() turns an import error into a _FailedTest case, reported below.
    except Exception:
        write_xml(result, name, [(name + ".import", 0.0, "error", traceback.format_exc())])
        return 1
    runner = unittest.TextTestRunner(resultclass=_Recorder, verbosity=2, stream=sys.stdout)
    outcome = runner.run(suite)
    if not outcome.cases:
        outcome.cases.append((name + ".no_tests", 0.0, "error", "the file holds no test cases"))
    write_xml(result, name, outcome.cases)
    return 0 if all(c[2] in (None, "skipped") for c in outcome.cases) else 1


if __name__ == "__main__":
    sys.exit(main())
