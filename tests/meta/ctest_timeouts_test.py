#!/usr/bin/python3
"""Every ctest test of the build has a TIMEOUT property of a positive number of seconds (the
lcplan_test helper's default of 300 s, or the value a CMakeLists.txt gives), so a hung test fails
on its own instead of running into the CI job's limit.

Usage: ctest_timeouts_test.py CTEST BUILD_DIR. Reads `ctest --show-only=json-v1` (nothing runs).
"""
import json
import subprocess
import sys


def main():
    ctest, build_dir = sys.argv[1], sys.argv[2]
    out = subprocess.run([ctest, "--show-only=json-v1"], cwd=build_dir, check=True,
                         capture_output=True, text=True, timeout=120).stdout
    tests = json.loads(out)["tests"]
    bad = []
    for test in tests:
        props = {p["name"]: p["value"] for p in test.get("properties", [])}
        value = props.get("TIMEOUT")
        try:
            ok = float(value) > 0
        except (TypeError, ValueError):
            ok = False
        if not ok:
            bad.append("%s: TIMEOUT %r" % (test["name"], value))
    if not tests:
        sys.exit("ctest lists no tests in %s" % build_dir)
    if bad:
        sys.exit("%d of %d tests have no usable TIMEOUT:\n  %s" % (len(bad), len(tests),
                                                                   "\n  ".join(bad)))
    print("%d tests, each with a TIMEOUT" % len(tests))


if __name__ == "__main__":
    main()
