#!/usr/bin/env bash
# `make fuzz`: runs every libFuzzer target in BUILD_DIR/fuzz (lcplan-fuzz-*) for FUZZ_SECONDS
# (default 30) each, starting from its committed seed corpus (tests/fuzz/corpus/<target>) plus the
# shipped maps, models, small bundles and experiment configs, and prints each target's
# executions. A crash stops the run with a non-zero exit and leaves the reproducer (crash-*) in
# BUILD_DIR/fuzz/artifacts; add it to tests/fuzz/corpus/<target>/ so that ctest replays it from
# then on.
set -euo pipefail
build_dir=${1:-build-fuzz}
seconds=${FUZZ_SECONDS:-30}
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
shopt -s nullglob
fuzzers=()
for f in "$build_dir"/fuzz/lcplan-fuzz-*; do
  # Only the programs: the logs of an earlier run sit beside them (lcplan-fuzz-<name>.log).
  [[ -f "$f" && -x "$f" && "$f" != *.log ]] && fuzzers+=("$f")
done
[ ${#fuzzers[@]} -gt 0 ] || { echo "fuzz: no fuzz targets in $build_dir/fuzz" >&2; exit 1; }
mkdir -p "$build_dir/fuzz/artifacts"
# AddressSanitizer's allocator is most of a target's cost when the code under test allocates per
# token (yaml-cpp: lcplan-fuzz-experiment-config's CPU time per input fell 1.7x with these): a 16 MB
# quarantine instead of 256 MB (a freed block still outlives many executions' allocations, so a
# use after free within one is caught), allocation stacks of 5 frames in a report (replaying the
# reproducer shows them whole), and no 0xbe fill of new blocks (ASan never reports that memory).
export ASAN_OPTIONS="${ASAN_OPTIONS:-quarantine_size_mb=16:malloc_context_size=5:max_malloc_fill_size=0}"
summary=()
for fuzzer in "${fuzzers[@]}"; do
  name=$(basename "$fuzzer")
  target=${name#lcplan-fuzz-}
  corpus="$build_dir/fuzz/corpus/$name"
  mkdir -p "$corpus"
  for seed in "$root/tests/fuzz/corpus/$target"/*; do cp -n "$seed" "$corpus"/; done
  case "$target" in
    map-parser) cp -n "$root"/data/maps/*_256.map "$corpus"/ ;;
    model-loader) cp -n "$root"/models/*.lcm "$corpus"/ ;;
    experiment-config) cp -n "$root"/bench/experiments/*.yaml "$corpus"/ ;;
  esac
  echo "== $name (${seconds}s, corpus $corpus)"
  log="$build_dir/fuzz/$name.log"
  status=0
  "$fuzzer" -max_total_time="$seconds" -max_len=1100000 -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix="$build_dir/fuzz/artifacts/" "$corpus" > "$log" 2>&1 || status=$?
  grep -E '^(#[0-9]+ +(INITED|DONE)|stat::number_of_executed_units|SUMMARY)' "$log" || true
  if [ "$status" -ne 0 ]; then
    tail -40 "$log" >&2
    echo "fuzz: $name failed (exit $status); log $log, reproducer in $build_dir/fuzz/artifacts" >&2
    exit "$status"
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  summary+=("$name executions=${execs:-?}")
done
printf 'fuzz: %s\n' "${summary[@]}"
echo "fuzz: every target ran ${seconds}s without a crash"
