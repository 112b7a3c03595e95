#!/usr/bin/env bash
# `lcplan drive` benchmark (issue 25): generated scenarios (lcplan drive-scenarios: people crossing
# an obstacle-free route at the times the robot would be there, a share of them turning onto it)
# per map and robot, each driven three times through one lcplan-server on 127.0.0.1: perfect
# prediction with switch_margin 0 and 0.05, and constant_velocity with 0. Replan period 0.5 s,
# budget 200 ms. Prints one JSON line (bench/drive/summarize.py): per robot and in all, the
# arrival share, collisions with each prediction, the median time to goal over the obstacle-free
# plan's duration, replans answered within their deadline, plan switches with and without the
# margin, replan latency and warm-start outcomes.
#
# Default (what `make bench` runs): 1 scenario per robot on Berlin_1_512. --full: 30 scenarios per
# shipped _1_512 map (Berlin, Boston, London) and robot, as the issue asks (hours on 2 cores).
# Usage: bench/drive/drive_bench.sh [BUILD_DIR] [--full] [--count N] [--maps "A B"]
#        [--models "first_order second_order"] [--seed S] [--keep DIR]
# Bounded: each run ends at its scenario's duration limit; the server is stopped on exit.
set -euo pipefail
build_dir=build
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then build_dir=$1; shift; fi
count=1
maps="Berlin_1_512"
models="first_order second_order"
seed=25
keep=""
while [ $# -gt 0 ]; do
  case "$1" in
    --full) count=30; maps="Berlin_1_512 Boston_1_512 London_1_512"; shift ;;
    --count) count=$2; shift 2 ;;
    --maps) maps=$2; shift 2 ;;
    --models) models=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --keep) keep=$2; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "drive_bench: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
root="$(cd "$(dirname "$(realpath "${BASH_SOURCE[0]}")")/../.." && pwd)"
bin="$build_dir/bin"
work=$(mktemp -d)
server_pid=""
cleanup() {
  if [ -n "$server_pid" ]; then kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; fi
  if [ -n "$keep" ]; then mkdir -p "$keep" && cp -r "$work"/. "$keep"/; fi
  rm -rf "$work"
}
trap cleanup EXIT
mkdir -p "$work/models" "$work/maps" "$work/scenarios" "$work/runs"
for m in $models; do ln -s "$(realpath "$root/models/$m.lcm")" "$work/models/"; done
for m in $maps; do ln -s "$(realpath "$build_dir/maps/$m.lcmap")" "$work/maps/"; done
port=$((30000 + (RANDOM % 3000) * 10))
server="127.0.0.1:$port"
"$bin/lcplan-server" --listen "$server" --metrics-listen "" --models "$work/models" \
  --maps "$work/maps" --allow-artifact-links-outside --max-inflight 1 --no-request-log > "$work/server.log" 2>&1 &
server_pid=$!
"$bin/lcplan" health --server "$server" --wait-ms 60000 > /dev/null
cd "$root"
for map in $maps; do
  for model in $models; do
    "$bin/lcplan" drive-scenarios --server "$server" --map "$map" --model "$model" \
      --count "$count" --seed "$seed" --out "$work/scenarios" > /dev/null
  done
done
for f in "$work"/scenarios/*.yaml; do
  name=$(basename "$f" .yaml)
  "$bin/lcplan" drive "$f" --server "$server" --json --prediction perfect --switch-margin 0 \
    >> "$work/runs/perfect_0.jsonl"
  "$bin/lcplan" drive "$f" --server "$server" --json --prediction perfect --switch-margin 0.05 \
    >> "$work/runs/perfect_0.05.jsonl"
  "$bin/lcplan" drive "$f" --server "$server" --json --prediction constant_velocity \
    --switch-margin 0 >> "$work/runs/constant_velocity_0.jsonl"
  echo "drive_bench: $name done" >&2
done
/usr/bin/python3 "$root/bench/drive/summarize.py" "$work/runs"
