#!/usr/bin/env bash
# `make bench`: runs every benchmark program in BUILD_DIR/bin (lcplan-bench-*), one after the
# other so they do not compete for the two cores. Google Benchmark programs print their table;
# bench programs that print JSON lines print those. Extra arguments go to every program. Each
# program's wall time is printed after it, the total at the end, with what the build type means
# for the numbers.
set -euo pipefail
build_dir=${1:-build}
shift || true
shopt -s nullglob
programs=("$build_dir"/bin/lcplan-bench-*)
if [ ${#programs[@]} -eq 0 ]; then
  echo "bench: no benchmark programs in $build_dir/bin (configure with -DLCPLAN_BUILD_BENCHMARKS=ON)" >&2
  exit 1
fi

# The build type the programs were compiled with and its flags (CMakeCache.txt), "" when unknown.
cache_value() { sed -n "s/^$1:[A-Z]*=//p" "$build_dir/CMakeCache.txt" 2>/dev/null || true; }
build_type="$(cache_value CMAKE_BUILD_TYPE)"
build_flags="$(cache_value "CMAKE_CXX_FLAGS_${build_type^^}")"

now_s() { date +%s.%N; }
seconds() { awk -v a="$1" -v b="$2" 'BEGIN {d = b - a; if (d >= 100) printf "%.0f s", d; else printf "%.1f s", d}'; }

start=$(now_s)
for program in "${programs[@]}"; do
  echo "== $(basename "$program")"
  t0=$(now_s)
  "$program" "$@"
  echo "== $(basename "$program"): $(seconds "$t0" "$(now_s)")"
  echo
done
echo "bench: ${#programs[@]} programs in $(seconds "$start" "$(now_s)")"

# Debian's libbenchmark prints "***WARNING*** Library was built as DEBUG. Timings may be
# affected.": Debian builds the library itself without NDEBUG (with -O2). The library only runs
# the timing loop; what it times is lcplan's code, compiled into these programs with this build's
# flags (bench/CMakeLists.txt, lcplan_benchmark: the build's CMAKE_BUILD_TYPE, no flags of its own).
case "$build_type" in
  RelWithDebInfo | Release)
    echo "note: the \"Library was built as DEBUG\" warning is about Debian's libbenchmark (the timing" \
      "loop), not about what is timed: lcplan's code here is built $build_type ($build_flags)," \
      "so it does not change these numbers"
    ;;
  *)
    echo "note: $build_dir is built as ${build_type:-an unknown build type}, not RelWithDebInfo or" \
      "Release: these numbers time unoptimised code (make bench builds RelWithDebInfo)"
    ;;
esac
