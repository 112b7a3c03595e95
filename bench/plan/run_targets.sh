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
for robot in $ROBOTS; do
  "$BIN" --maps data/maps --map Berlin_1_512,Boston_1_512,London_1_512 \
    --model "$MODELS/$robot.lcm" --planners "$PLANNERS" --blossom 8 \
    --problems "$PROBLEMS" --seeds "$SEEDS" --budget-ms "$BUDGET_MS" --threads "$THREADS" \
    --json --ompl-log "$OUT/$robot.log" > "$OUT/$robot.jsonl"
done
python3 bench/plan/target_table.py "$OUT"/*.jsonl --markdown "$OUT/targets.md"
