#!/usr/bin/env bash
# The planner target table: Berlin/Boston/London _1_512, 10 problems each, 3 seeds, 2 s budget,
# blossom 8, all six planners, both robots; then bench/plan/target_table.py over the runs.
# 3 maps x 10 problems x 3 seeds x 6 planners x 2 robots = 1080 runs of 2 s: about 36 min with
# THREADS=1 (each run is single-threaded; more threads share the cores and cut iterations).
#
# Usage: bench/plan/run_targets.sh [OUT_DIR]   (env: BIN, MODELS, SEEDS, PROBLEMS, BUDGET_MS,
#        PLANNERS, THREADS, ROBOTS)
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-bench/plan/results}
BIN=${BIN:-build/bin/lcplan-plan-bench}
MODELS=${MODELS:-models}
SEEDS=${SEEDS:-3}
PROBLEMS=${PROBLEMS:-10}
BUDGET_MS=${BUDGET_MS:-2000}
PLANNERS=${PLANNERS:-dirt_rand,dirt_lc,dirt_ma,rrt_lc,sst,rrt}
THREADS=${THREADS:-1}
ROBOTS=${ROBOTS:-"first_order second_order"}
mkdir -p "$OUT"
# The provenance every committed table states (commit, date, command, machine state).
COMMIT="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
git diff --quiet HEAD -- core bench models 2>/dev/null || COMMIT="$COMMIT plus uncommitted changes"
STARTED="$(date -u +%Y-%m-%dT%H:%M:%SZ)"
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"
for robot in $ROBOTS; do
  "$BIN" --maps data/maps --map Berlin_1_512,Boston_1_512,London_1_512 \
    --model "$MODELS/$robot.lcm" --planners "$PLANNERS" --blossom 8 \
    --problems "$PROBLEMS" --seeds "$SEEDS" --budget-ms "$BUDGET_MS" --threads "$THREADS" \
    --json --ompl-log "$OUT/$robot.log" > "$OUT/$robot.jsonl"
done
python3 bench/plan/target_table.py "$OUT"/*.jsonl --markdown "$OUT/targets.md.body"
{
  echo "> Provenance: commit $COMMIT; runs from $STARTED to $(date -u +%Y-%m-%dT%H:%M:%SZ);"
  echo "> command \`BIN=$BIN MODELS=$MODELS SEEDS=$SEEDS PROBLEMS=$PROBLEMS BUDGET_MS=$BUDGET_MS"
  echo "> PLANNERS=$PLANNERS THREADS=$THREADS ROBOTS='$ROBOTS' bench/plan/run_targets.sh\`;"
  echo "> machine: $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')),"
  echo "> load average $LOAD_BEFORE before the runs and $(cut -d' ' -f1-3 /proc/loadavg) after;"
  echo "> models: $(cd "$MODELS" && sha256sum ./*.lcm | awk '{printf "%s %.12s ", $2, $1}')"
  echo
  cat "$OUT/targets.md.body"
} >"$OUT/targets.md"
rm -f "$OUT/targets.md.body"
