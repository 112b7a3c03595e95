#!/usr/bin/env bash
# `make fuzz`: runs every libFuzzer target in BUILD_DIR/fuzz for FUZZ_SECONDS (default 30) each,
# seeded from the shipped maps and models so the fuzzers start from valid inputs. A crash stops
# the run with a non-zero exit and leaves the reproducer (crash-*) in BUILD_DIR/fuzz/artifacts.
set -euo pipefail
build_dir=${1:-build-fuzz}
seconds=${FUZZ_SECONDS:-30}
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
shopt -s nullglob
fuzzers=("$build_dir"/fuzz/lcplan-fuzz-*)
[ ${#fuzzers[@]} -gt 0 ] || { echo "fuzz: no fuzz targets in $build_dir/fuzz" >&2; exit 1; }
mkdir -p "$build_dir/fuzz/artifacts"
for fuzzer in "${fuzzers[@]}"; do
  name=$(basename "$fuzzer")
  corpus="$build_dir/fuzz/corpus/$name"
  mkdir -p "$corpus"
  case "$name" in
    *map-parser*) cp -n "$root"/data/maps/*_256.map "$corpus"/ 2>/dev/null || true ;;
    *bundle*) for m in "$build_dir"/maps/*_256.lcmap "$root"/build/maps/*_256.lcmap; do
                cp -n "$m" "$corpus"/ 2>/dev/null || true; done ;;
    *model*) cp -n "$root"/models/*.lcm "$corpus"/ 2>/dev/null || true ;;
  esac
  echo "== $name (${seconds}s, corpus $corpus)"
  "$fuzzer" -max_total_time="$seconds" -max_len=1100000 -rss_limit_mb=4096 \
    -artifact_prefix="$build_dir/fuzz/artifacts/" "$corpus"
done
echo "fuzz: every target ran ${seconds}s without a crash"
