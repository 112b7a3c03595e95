#!/usr/bin/env bash
# bench/run.sh (`make bench`) on a stand-in build directory: two "benchmark programs" (scripts
# that print Debian libbenchmark's DEBUG warning and take a moment) must each be followed by their
# wall time, the run by its total, and the note must say what the build type means for the
# numbers: a RelWithDebInfo build times optimised code (the warning is about the library), a
# Debug build does not.
# Usage: bench_run_test.sh SOURCE_DIR
set -euo pipefail
ROOT=$1
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}

mkdir -p "$WORK/build/bin"
for name in a b; do
  cat >"$WORK/build/bin/lcplan-bench-$name" <<'SH'
#!/usr/bin/env bash
echo "***WARNING*** Library was built as DEBUG. Timings may be affected."
echo "args: $*"
sleep 0.3
SH
  chmod +x "$WORK/build/bin/lcplan-bench-$name"
done
cache() {  # BUILD_TYPE FLAGS
  printf 'CMAKE_BUILD_TYPE:STRING=%s\nCMAKE_CXX_FLAGS_%s:STRING=%s\n' "$1" "${1^^}" "$2" \
    >"$WORK/build/CMakeCache.txt"
}

cache RelWithDebInfo "-O2 -g -DNDEBUG"
bash "$ROOT/bench/run.sh" "$WORK/build" --extra >"$WORK/out" 2>&1 || { cat "$WORK/out" >&2; fail "run.sh failed"; }
cat "$WORK/out"
grep -q '^args: --extra$' "$WORK/out" || fail "the extra argument did not reach the programs"
for name in a b; do
  grep -qE "^== lcplan-bench-$name: 0\.[3-9] s$" "$WORK/out" || fail "no wall time after lcplan-bench-$name"
done
grep -qE '^bench: 2 programs in 0\.[6-9] s$|^bench: 2 programs in [1-9]\.[0-9] s$' "$WORK/out" \
  || fail "no total duration"
grep -qF "built RelWithDebInfo (-O2 -g -DNDEBUG), so it does not change these numbers" "$WORK/out" \
  || fail "no note on the DEBUG warning for an optimised build"

cache Debug "-g"
bash "$ROOT/bench/run.sh" "$WORK/build" >"$WORK/out" 2>&1 || { cat "$WORK/out" >&2; fail "run.sh failed (Debug)"; }
grep -qF "is built as Debug, not RelWithDebInfo or Release: these numbers time unoptimised code" \
  "$WORK/out" || { cat "$WORK/out" >&2; fail "no warning for a Debug build"; }
echo "bench_run_test: passed"
