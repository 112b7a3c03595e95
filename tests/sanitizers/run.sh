#!/usr/bin/env bash
# `make test-sanitize`: the ctest suite built with LCPLAN_SANITIZE=address (ASan + UBSan, no
# recovery from undefined behaviour) in BUILD_DIR-asan, then the concurrency tests built with
# LCPLAN_SANITIZE=thread in BUILD_DIR-tsan. Debian's gRPC, Abseil, Protobuf and Fontconfig are not
# instrumented; the suppression files next to this script name them, and only them, with reasons.
# Prints the wall time of each phase.
#
# Usage: tests/sanitizers/run.sh [BUILD_DIR] [JOBS] [ASAN_TEST_REGEX]
#   ASAN_TEST_REGEX (default: every test) restricts the address run, e.g. '^(Server|Plan)'.
#   SANITIZERS="address thread" (environment) picks the runs.
#   ASAN_SUITES="server|plan|learn" (environment) makes the address run build only those suites'
#   test programs and run their tests (ctest labels: a program's first word, server_e2e_test ->
#   server). `make test` runs no sanitizer stage: that subset alone took about 22 minutes cold on
#   2 cores (README.md, Testing).
set -euo pipefail
build_dir=${1:-build}
jobs=${2:-$(nproc)}
asan_regex=${3:-}
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$root"
# The tests that exercise threads: the server, plan and learn suites (worker pool, server under
# concurrent load, planners sharing a world, parallel training), plus the load generator and the
# request-path fuzz replay.
tsan_suites='server|plan|learn'
tsan_extra_regex='^(ClientTest\.Load|fuzz_replay_request)'

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=0"
export LSAN_OPTIONS="suppressions=$here/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$here/ubsan.supp"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$here/tsan.supp"
# Wall-clock thresholds and budgets of tests (tests/support/timing.h) scale by this factor: code
# built with ASan + UBSan runs about 2-4 times slower, with TSan 5-15 times.
asan_time_slack=${LCPLAN_TEST_TIME_SLACK:-4}
tsan_time_slack=${LCPLAN_TEST_TIME_SLACK:-10}

phase() {  # phase NAME COMMAND...: runs and times it
  local name=$1 t0 rc=0
  shift
  t0=$(date +%s)
  "$@" || rc=$?
  echo "test-sanitize: $name took $(( $(date +%s) - t0 )) s (exit $rc)"
  return "$rc"
}

# The ninja targets of the test programs of SUITES (e.g. "server|plan"), with what they run.
suite_targets() {  # suite_targets DIR SUITES
  ninja -C "$1" -t targets all | sed -n -E "s/^(($2)_[a-z0-9_]*test): phony$/\1/p" | sort -u
  echo lcplan-server
}

configure() {  # configure SANITIZER DIR
  cmake -S . -B "$2" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLCPLAN_SANITIZE="$1" \
    -DLCPLAN_BUILD_BENCHMARKS=OFF > /dev/null
}

bundles() {  # bundles SANITIZER DIR
  # Bundles are data: the normal build's (`make build` has just refreshed them) are used when
  # present, an instrumented lcplan-prep takes minutes to make them.
  if [ -d "$build_dir/maps" ]; then
    [ -e "$2/maps" ] || ln -s "$(realpath "$build_dir/maps")" "$2/maps"
    return 0
  fi
  cmake --build "$2" -j "$jobs" --target lcplan-prep
  phase "$1 bundles" bash deploy/bundle-maps.sh "$2"
}

run_tests() {  # run_tests NAME DIR CTEST_ARGS...
  local name=$1 dir=$2
  shift 2
  phase "$name" bash -c 'cd "$0" && ctest --output-on-failure --timeout 1200 "$@"' \
    "$dir" -j "$jobs" "$@"
}

run_address() {
  local dir="$build_dir-asan"
  configure address "$dir"
  if [ -n "${ASAN_SUITES:-}" ]; then
    # shellcheck disable=SC2046
    phase "address build ($ASAN_SUITES)" cmake --build "$dir" -j "$jobs" --target \
      $(suite_targets "$dir" "$ASAN_SUITES")
    bundles address "$dir"
    run_tests "address tests ($ASAN_SUITES)" "$dir" -L "^($ASAN_SUITES)\$"
  else
    phase "address build" cmake --build "$dir" -j "$jobs"
    bundles address "$dir"
    run_tests "address tests" "$dir" ${asan_regex:+-R "$asan_regex"}
  fi
}

run_thread() {
  local dir="$build_dir-tsan"
  configure thread "$dir"
  # shellcheck disable=SC2046
  phase "thread build" cmake --build "$dir" -j "$jobs" --target \
    $(suite_targets "$dir" "$tsan_suites") client_e2e_test lcplan lcplan-prep \
    lcplan-fuzz-request-path-replay
  bundles thread "$dir"
  run_tests "thread tests ($tsan_suites)" "$dir" -L "^($tsan_suites)\$"
  run_tests "thread tests (load, request path)" "$dir" -R "$tsan_extra_regex"
}

for sanitizer in ${SANITIZERS:-address thread}; do
  case "$sanitizer" in
    address) LCPLAN_TEST_TIME_SLACK=$asan_time_slack run_address ;;
    thread) LCPLAN_TEST_TIME_SLACK=$tsan_time_slack run_thread ;;
    *) echo "test-sanitize: unknown sanitizer $sanitizer" >&2; exit 2 ;;
  esac
done
echo "test-sanitize: no sanitizer report"
