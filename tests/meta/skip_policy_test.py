#!/usr/bin/python3
"""A skip must not hide a failure (cmake/SkipPolicy.cmake): two checks.

fixture  Configures, builds and runs tests/meta/skip_fixture (tests that fail and skip on purpose,
         registered with lcplan's own lcplan_test) in BUILD_DIR/meta-skip-fixture, and requires
         ctest's verdicts: the fixture whose SetUpTestSuite fails and the undeclared GTEST_SKIP are
         Failed, the declared skip is Skipped, the healthy test Passed, and ctest exits non-zero
         (the run is red).
suite    Reads `ctest --show-only=json-v1` of BUILD_DIR (nothing runs): every GoogleTest test of
         the suite fails on "[  SKIPPED ]" and has no skip expression, and no test has a skip
         expression or SKIP_RETURN_CODE, unless tests/allowed_skips.txt names it.

Usage: skip_policy_test.py fixture CMAKE CTEST SOURCE_DIR BUILD_DIR
       skip_policy_test.py suite CTEST SOURCE_DIR BUILD_DIR
"""
import json
import os
import re
import shutil
import subprocess
import sys

SKIPPED = r"\[  SKIPPED \]"
EXPECTED = {
    "BrokenFixture.Runs": "Failed",
    "UndeclaredSkip.Skips": "Failed",
    "DeclaredSkip.Skips": "Skipped",
    "Healthy.Passes": "Passed",
}


def run(cmd, cwd=None, timeout=900):
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)


def allowed_skips(path):
    names = set()
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                names.add(line.split()[0])
    return names


def check_fixture(cmake, ctest, source_dir, build_dir):
    fixture_src = os.path.join(source_dir, "tests", "meta", "skip_fixture")
    fixture_build = os.path.join(build_dir, "meta-skip-fixture")
    shutil.rmtree(fixture_build, ignore_errors=True)
    configure = [cmake, "-S", fixture_src, "-B", fixture_build, "-G", "Ninja",
                 "-DCMAKE_BUILD_TYPE=Release", "-DLCPLAN_SOURCE_DIR=" + source_dir]
    if shutil.which("ccache"):
        configure.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
    for cmd in (configure, [cmake, "--build", fixture_build]):
        r = run(cmd)
        if r.returncode != 0:
            sys.exit("%s failed:\n%s%s" % (" ".join(cmd), r.stdout, r.stderr))
    r = run([ctest, "--timeout", "60"], cwd=fixture_build)
    verdicts = {}
    for m in re.finditer(r"Test\s+#\d+: (\S+) \.+\s*(?:\*+)?(Passed|Failed|Skipped|Not Run)",
                         r.stdout):
        verdicts[m.group(1)] = m.group(2)
    problems = ["%s: %s, expected %s" % (name, verdicts.get(name, "missing"), want)
                for name, want in EXPECTED.items() if verdicts.get(name) != want]
    if r.returncode == 0:
        problems.append("ctest exited 0 although tests failed on purpose")
    if problems:
        sys.exit("the skip policy does not hold:\n  %s\nctest output:\n%s" %
                 ("\n  ".join(problems), r.stdout))
    print("fixture: %s; ctest exit %d" %
          (", ".join("%s %s" % kv for kv in sorted(verdicts.items())), r.returncode))


def check_suite(ctest, source_dir, build_dir):
    allowed = allowed_skips(os.path.join(source_dir, "tests", "allowed_skips.txt"))
    r = run([ctest, "--show-only=json-v1"], cwd=build_dir, timeout=120)
    if r.returncode != 0:
        sys.exit("ctest --show-only failed:\n" + r.stderr)
    tests = json.loads(r.stdout)["tests"]
    bad, gtests = [], 0
    for test in tests:
        name = test["name"]
        props = {p["name"]: p["value"] for p in test.get("properties", [])}
        skips = props.get("SKIP_REGULAR_EXPRESSION") or props.get("SKIP_RETURN_CODE") is not None
        if name in allowed:
            continue
        if skips:
            bad.append("%s can be skipped (%s)" % (name, {k: v for k, v in props.items()
                                                         if k.startswith("SKIP")}))
        if any("--gtest_filter=" in a for a in test.get("command", [])):
            gtests += 1
            if SKIPPED not in (props.get("FAIL_REGULAR_EXPRESSION") or []):
                bad.append("%s (GoogleTest) does not fail on %r" % (name, SKIPPED))
    if gtests == 0:
        sys.exit("no GoogleTest test in %s" % build_dir)
    unknown = allowed - {t["name"] for t in tests}
    if unknown:
        bad.append("tests/allowed_skips.txt names tests the suite lacks: %s" % sorted(unknown))
    if bad:
        sys.exit("%d problem(s):\n  %s" % (len(bad), "\n  ".join(bad)))
    print("suite: %d tests (%d GoogleTest) can only be skipped if declared (%d declared)" %
          (len(tests), gtests, len(allowed)))


def main():
    if len(sys.argv) == 6 and sys.argv[1] == "fixture":
        check_fixture(*sys.argv[2:])
    elif len(sys.argv) == 5 and sys.argv[1] == "suite":
        check_suite(*sys.argv[2:])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
