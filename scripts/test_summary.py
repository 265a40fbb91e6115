#!/usr/bin/python3
"""Counts the test cases in catkin's JUnit XML results and prints 'N passed, N failed, N skipped'.

Each failed case is printed with the last lines of its failure message (the assertion and what
the test logged with it), so a CI log that keeps only the tail still tells why.
Exits 1 if any case failed or errored, or if no test ran at all."""
import pathlib
import sys
import xml.etree.ElementTree as ET

MESSAGE_LINES = 6


def failure_lines(problem, keep=MESSAGE_LINES):
    """The last `keep` non-empty lines of a failure's message and text, each cut to 200 chars."""
    text = "\n".join(part for part in (problem.get("message"), problem.text) if part)
    lines = [line.rstrip()[:200] for line in text.splitlines() if line.strip()]
    return lines[-keep:]


def main(results_dir):
    passed = failed = skipped = 0
    failures = []
    for path in sorted(pathlib.Path(results_dir).rglob("*.xml")):
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as error:
            print(f"{path}: unreadable result ({error})")
            failed += 1
            continue
        for case in root.iter("testcase"):
            problem = case.find("failure")
            if problem is None:
                problem = case.find("error")
            if problem is not None:
                failed += 1
                failures.append((path.name, case, problem))
            elif case.find("skipped") is not None:
                skipped += 1
            else:
                passed += 1
    for name, case, problem in failures:
        print(f"FAILED: {name}: {case.get('classname')}.{case.get('name')}")
        for line in failure_lines(problem):
            print(f"    {line}")
    print(f"{passed} passed, {failed} failed, {skipped} skipped")
    return 1 if failed or passed == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "build/test_results"))
