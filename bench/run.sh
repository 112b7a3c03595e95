#!/usr/bin/env bash
# `make bench`: runs every benchmark program in BUILD_DIR/bin (lcplan-bench-*), one after the
# other so they do not compete for the two cores. Google Benchmark programs print their table;
# bench programs that print JSON lines print those. Extra arguments go to every program.
set -euo pipefail
build_dir=${1:-build}
shift || true
shopt -s nullglob
programs=("$build_dir"/bin/lcplan-bench-*)
if [ ${#programs[@]} -eq 0 ]; then
  echo "bench: no benchmark programs in $build_dir/bin (configure with -DLCPLAN_BUILD_BENCHMARKS=ON)" >&2
  exit 1
fi
for program in "${programs[@]}"; do
  echo "== $(basename "$program")"
  "$program" "$@"
  echo
done
