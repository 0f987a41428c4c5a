#!/usr/bin/python3
"""Reads a JUnit XML file with Debian's python3-junitparser (a consumer that is not ours) and
prints what it saw as JSON: the counts the file states, the counts of its test cases, and every
case's classname, name, time and result (failure / error / skipped, message, type, text).

Usage: read_junit.py FILE   (exit 1 with one line when junitparser is missing or cannot read)
"""
import json
import sys

try:
    from junitparser import JUnitXml, TestSuite, Failure, Error, Skipped
except ImportError as error:
    print("read_junit.py: python3-junitparser is not installed (%s)" % error, file=sys.stderr)
    sys.exit(1)


def result_of(case):
    for result in case.result:
        kind = ("failure" if isinstance(result, Failure) else
                "error" if isinstance(result, Error) else
                "skipped" if isinstance(result, Skipped) else type(result).__name__)
        return {"kind": kind, "message": result.message or "", "type": result.type or "",
                "text": result.text or ""}
    return {"kind": "passed", "message": "", "type": "", "text": ""}


def main():
    try:
        xml = JUnitXml.fromfile(sys.argv[1])
    except Exception as error:  # junitparser raises lxml's or ElementTree's errors
        print("read_junit.py: %s: %s" % (sys.argv[1], error), file=sys.stderr)
        sys.exit(1)
    suites = [xml] if isinstance(xml, TestSuite) else list(xml)
    out = {"stated": {"tests": xml.tests, "failures": xml.failures, "errors": xml.errors,
                      "skipped": xml.skipped},
           "suites": []}
    for suite in suites:
        cases = []
        for case in suite:
            entry = {"classname": case.classname, "name": case.name, "time": case.time}
            entry.update(result_of(case))
            cases.append(entry)
        out["suites"].append({
            "name": suite.name,
            "stated": {"tests": suite.tests, "failures": suite.failures, "errors": suite.errors,
                       "skipped": suite.skipped},
            "cases": cases})
    print(json.dumps(out))


if __name__ == "__main__":
    main()
