#!/usr/bin/python3
"""Every fuzz target's committed corpus is replayed: each fuzz_replay_<target> ctest test names
tests/fuzz/corpus/<target> among its inputs, that directory exists and holds at least one file, and
every directory of tests/fuzz/corpus belongs to a replayed target. A reproducer added there, as
tests/fuzz/run.sh says to, then runs on every `make test`.

Usage: fuzz_corpus_test.py CTEST BUILD_DIR SOURCE_DIR. Reads `ctest --show-only=json-v1`.
"""
import json
import os
import subprocess
import sys

PREFIX = "fuzz_replay_"


def main():
    ctest, build_dir, source_dir = sys.argv[1], sys.argv[2], sys.argv[3]
    corpus_root = os.path.realpath(os.path.join(source_dir, "tests", "fuzz", "corpus"))
    out = subprocess.run([ctest, "--show-only=json-v1"], cwd=build_dir, check=True,
                         capture_output=True, text=True, timeout=120).stdout
    tests = [t for t in json.loads(out)["tests"] if t["name"].startswith(PREFIX)]
    if not tests:
        sys.exit("ctest lists no %s* tests in %s" % (PREFIX, build_dir))
    bad = []
    replayed = set()
    for test in tests:
        target = test["name"][len(PREFIX):]
        want = os.path.join(corpus_root, target)
        args = [os.path.realpath(a) for a in test.get("command", [])[1:]]
        if want not in args:
            bad.append("%s does not replay %s (its inputs: %s)" % (test["name"], want, " ".join(args)))
            continue
        if not os.path.isdir(want):
            bad.append("%s: %s is not a directory" % (test["name"], want))
            continue
        files = [f for f in os.listdir(want) if os.path.isfile(os.path.join(want, f))]
        if not files:
            bad.append("%s: %s holds no seed file" % (test["name"], want))
            continue
        replayed.add(target)
    targets = {t["name"][len(PREFIX):] for t in tests}
    for d in sorted(os.listdir(corpus_root)):
        if os.path.isdir(os.path.join(corpus_root, d)) and d not in targets:
            bad.append("tests/fuzz/corpus/%s belongs to no fuzz target" % d)
    if bad:
        sys.exit("%d problem(s) with the fuzz corpora:\n  %s" % (len(bad), "\n  ".join(bad)))
    print("%d fuzz targets, each replaying its corpus: %s" % (len(tests), ", ".join(sorted(replayed))))


if __name__ == "__main__":
    main()
