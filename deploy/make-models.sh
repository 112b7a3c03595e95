#!/usr/bin/env bash
# Reproduces the shipped learned-controller models: datagen + train + eval with fixed seeds, for
# both robots. Writes models/first_order.lcm, models/second_order.lcm and, in models/eval/, the
# training curves (CSV + PNG), the eval pictures and the eval JSON lines. Datasets go to
# BUILD_DIR/models/. Takes a few minutes on a 2-core machine.
#
#   bash deploy/make-models.sh [BUILD_DIR]     (default BUILD_DIR = build; `make models` runs this)
#
# With ROBOT=FILE (a robot file, see robots/), trains one model for that robot instead, with the
# default datagen and training options and seed 1: models/<file stem>.lcm, its curves and eval in
# models/eval/ (`make models ROBOT=FILE` runs this).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${1:-build}"
TRAIN="${BUILD_DIR}/bin/lcplan-train"
WORK="${BUILD_DIR}/models"
OUT=models
EVAL="${OUT}/eval"
if [[ ! -x "${TRAIN}" ]]; then
  echo "make-models: ${TRAIN} not found; build first (make build)" >&2
  exit 1
fi
mkdir -p "${WORK}" "${EVAL}"

run() {
  echo "+ $*" >&2
  "$@"
}

start=$(date +%s)
if [[ -n "${ROBOT:-}" ]]; then
  name=$(basename "${ROBOT%.*}")
  run "${TRAIN}" datagen --robot "${ROBOT}" --seed 1 -o "${WORK}/${name}.lcd" --json \
    > "${EVAL}/${name}.datagen.json"
  run "${TRAIN}" train --data "${WORK}/${name}.lcd" --robot "${ROBOT}" --seed 1 \
    -o "${OUT}/${name}.lcm" --curve-csv "${EVAL}/${name}.curve.csv" \
    --curve-png "${EVAL}/${name}.curve.png" --json > "${EVAL}/${name}.train.json"
  run "${TRAIN}" eval --model "${OUT}/${name}.lcm" --data "${WORK}/${name}.lcd" \
    --png-dir "${EVAL}" --json > "${EVAL}/${name}.eval.json"
  cat "${EVAL}/${name}.eval.json"
  echo "make-models: done in $(( $(date +%s) - start )) s: ${OUT}/${name}.lcm" >&2
  exit 0
fi
# Per robot: datagen options, train options. Seeds are fixed. Second order uses the paper's ε;
# first order halves them (ε_E 0.05 m, ε_R π/12): 4x the kept data, median reach error 0.05 m
# instead of 0.11 m with the paper's ε, combined MSE still < 0.01 (core/train/README.md).
declare -A DATAGEN_ARGS=(
  [first_order]="--controls 1200000 --eps-e 0.05 --eps-r 0.2617993878 --seed 1"
  [second_order]="--controls 6000000 --origins 144 --seed 1"
)
declare -A TRAIN_ARGS=(
  [first_order]="--seed 1 --epochs 600 --patience 60"
  [second_order]="--seed 1 --epochs 300 --patience 40"
)
for system in first_order second_order; do
  # shellcheck disable=SC2086
  run "${TRAIN}" datagen --system "${system}" ${DATAGEN_ARGS[${system}]} \
    -o "${WORK}/${system}.lcd" --json > "${EVAL}/${system}.datagen.json"
  # shellcheck disable=SC2086
  run "${TRAIN}" train --data "${WORK}/${system}.lcd" ${TRAIN_ARGS[${system}]} \
    -o "${OUT}/${system}.lcm" --curve-csv "${EVAL}/${system}.curve.csv" \
    --curve-png "${EVAL}/${system}.curve.png" --json > "${EVAL}/${system}.train.json"
  run "${TRAIN}" eval --model "${OUT}/${system}.lcm" --data "${WORK}/${system}.lcd" \
    --png-dir "${EVAL}" --json > "${EVAL}/${system}.eval.json"
  cat "${EVAL}/${system}.eval.json"
done
echo "make-models: done in $(( $(date +%s) - start )) s: ${OUT}/first_order.lcm ${OUT}/second_order.lcm" >&2
