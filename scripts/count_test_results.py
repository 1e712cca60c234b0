#!/usr/bin/env python3
"""Counts every gtest and rostest case in the JUnit XML files catkin writes, prints the failures and the closing
line "tests: N passed, M failed", and exits non-zero if anything failed or no test ran.

Usage: count_test_results.py RESULTS_DIR [COLCON_EXIT_STATUS]
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET


def cases_of(path):
    """(name, failed, message) for each test case in one JUnit file."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        return [(os.path.basename(path), True, "unreadable result file: %s" % error)]
    cases = []
    for case in root.iter("testcase"):
        problems = case.findall("failure") + case.findall("error")
        if case.get("status") == "notrun" or case.findall("skipped"):
            continue
        name = "%s.%s" % (case.get("classname", ""), case.get("name", ""))
        message = "; ".join((p.get("message") or p.text or "").strip()[:300] for p in problems)
        cases.append((name, bool(problems), message))
    return cases


def main():
    results_dir = sys.argv[1]
    colcon_status = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    passed, failed = 0, 0
    # rostest writes rostest-*.xml, one case for the whole launch, besides rosunit-*.xml with the test node's own
    # cases. The launch case is counted only when it failed (the node crashed, hung or never started), so a
    # passing rostest's cases are counted once.
    for path in sorted(glob.glob(os.path.join(results_dir, "**", "*.xml"), recursive=True)):
        base = os.path.basename(path)
        file_passed = file_failed = 0
        for name, is_failed, message in cases_of(path):
            if base.startswith("rostest-") and not is_failed:
                continue
            if is_failed:
                file_failed += 1
                print("FAILED %s (%s): %s" % (name, base, message))
            else:
                file_passed += 1
        if file_passed + file_failed:
            print("  %-48s %3d passed, %d failed" % (os.path.splitext(base)[0], file_passed, file_failed))
        passed += file_passed
        failed += file_failed
    if passed + failed == 0:
        print("no test results found in %s" % results_dir)
        failed = 1
    elif colcon_status != 0 and failed == 0:
        print("the test run failed (exit %d) without a failing case: see the log" % colcon_status)
        failed = 1
    print("tests: %d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
