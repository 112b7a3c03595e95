#!/usr/bin/env bash
# `make test-sanitize`: the ctest suite built with LCPLAN_SANITIZE=address (ASan + UBSan, no
# recovery from undefined behaviour) in BUILD_DIR-asan, then the concurrency tests built with
# LCPLAN_SANITIZE=thread in BUILD_DIR-tsan. Debian's gRPC, Abseil and Protobuf are not
# instrumented; the suppression files next to this script name them, and only them, with reasons.
# Prints the wall time of each phase.
#
# Usage: tests/sanitizers/run.sh [BUILD_DIR] [JOBS] [ASAN_TEST_REGEX]
#   ASAN_TEST_REGEX (default: every test) restricts the address run, e.g. '^(server|plan|learn)'.
#   SANITIZERS="address thread" (environment) picks the runs.
set -euo pipefail
build_dir=${1:-build}
jobs=${2:-$(nproc)}
asan_regex=${3:-}
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$root"
# The tests that exercise threads: the worker pool, the server under concurrent load, the load
# generator and the request-path fuzz replay.
tsan_regex='WorkerPool|ServerConcurrency|ServerLifecycle|ServerTest\.(Cancel|Stream|AnsweredPlan)|ClientTest\.Load|fuzz_replay_request'

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=0"
export LSAN_OPTIONS="suppressions=$here/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$here/ubsan.supp"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$here/tsan.supp"

phase() {  # phase NAME COMMAND...: runs and times it
  local name=$1 t0 rc=0
  shift
  t0=$(date +%s)
  "$@" || rc=$?
  echo "test-sanitize: $name took $(( $(date +%s) - t0 )) s (exit $rc)"
  return "$rc"
}

run_one() {  # run_one SANITIZER DIR CTEST_ARGS...
  local sanitizer=$1 dir=$2
  shift 2
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLCPLAN_SANITIZE="$sanitizer" \
    -DLCPLAN_BUILD_BENCHMARKS=OFF > /dev/null
  phase "$sanitizer build" cmake --build "$dir" -j "$jobs"
  # Bundles are data: the normal build's are used when present (an instrumented lcplan-prep takes
  # minutes to make them).
  if [ -d "$build_dir/maps" ] && [ ! -e "$dir/maps" ]; then
    ln -s "$(realpath "$build_dir/maps")" "$dir/maps"
  fi
  phase "$sanitizer bundles" bash deploy/bundle-maps.sh "$dir"
  phase "$sanitizer tests" bash -c 'cd "$0" && shift && ctest --output-on-failure --timeout 1200 "$@"' \
    "$dir" -j "$jobs" "$@"
}

for sanitizer in ${SANITIZERS:-address thread}; do
  case "$sanitizer" in
    address) run_one address "$build_dir-asan" ${asan_regex:+-R "$asan_regex"} ;;
    thread) run_one thread "$build_dir-tsan" -R "$tsan_regex" ;;
    *) echo "test-sanitize: unknown sanitizer $sanitizer" >&2; exit 2 ;;
  esac
done
echo "test-sanitize: no sanitizer report"
