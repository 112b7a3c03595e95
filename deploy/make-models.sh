#!/usr/bin/env bash
# Reproduces the shipped learned-controller models: datagen + train + eval with fixed seeds, for
# both robots. Writes models/first_order.lcm, models/second_order.lcm and, in models/eval/, the
# training curves (CSV + PNG), the eval pictures and the JSON lines of every step. Datasets go to
# BUILD_DIR/models/. Takes about 3 minutes on a 2-core machine.
#
#   bash deploy/make-models.sh [--dry-run] [BUILD_DIR]   (default build; `make models` runs this)
#
# With ROBOT=FILE (a robot file, see robots/), trains one model for that robot instead, with the
# recipe of the shipped model of its system (first or second order, below), ε_E scaled to the
# robot's longest edge: models/<file stem>.lcm, its curves, pictures and JSON lines in
# models/eval/ (`make models ROBOT=FILE` runs this).
#
# Every model's evaluation is printed against the targets below, with a WARNING line when the
# model falls short of them. --dry-run prints the recipe (the commands, with a robot file's
# scaling) and runs nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
DRY_RUN=0
if [[ "${1:-}" == "--dry-run" ]]; then
  DRY_RUN=1
  shift
fi
BUILD_DIR="${1:-build}"
TRAIN="${BUILD_DIR}/bin/lcplan-train"
WORK="${BUILD_DIR}/models"
OUT=models
EVAL="${OUT}/eval"
if [[ ! -x "${TRAIN}" ]]; then
  echo "make-models: ${TRAIN} not found; build first (make build)" >&2
  exit 1
fi

# The recipe, per system: what `make models` runs for the shipped robots and ROBOT=FILE runs for
# a robot file of that system. Seeds are fixed. Second order uses the paper's ε; first order
# halves them (ε_E 0.05 m, ε_R π/12): 4x the kept data, median reach error 0.05 m instead of 0.11 m
# with the paper's ε, combined MSE still < 0.01 (core/train/README.md).
declare -A DATAGEN_ARGS=(
  [first_order]="--controls 1200000 --eps-r 0.2617993878 --seed 1"
  [second_order]="--controls 6000000 --origins 144 --seed 1"
)
declare -A TRAIN_ARGS=(
  [first_order]="--seed 1 --epochs 600 --patience 60"
  [second_order]="--seed 1 --epochs 300 --patience 40"
)
# ε_E in metres for the shipped robot, whose longest edge is 3.5 m (0.7 m/s for 50 steps of
# 0.1 s). A robot file's ε_E is scaled by its longest edge over that one: a robot that is the
# shipped one scaled (track width and top speed by the same factor) then gets the shipped dataset
# scaled, as many examples that the same control budget, network, epochs and patience fit as well.
# ε_R (an angle) is not scaled; ε_V is datagen's quarter of the wheel-speed range already. A robot
# that turns more within its longest duration fits less well (README.md: quick.yaml).
declare -A EPS_E_M=([first_order]=0.05 [second_order]=0.2)
# Targets of the evaluation (lcplan-train eval: 4000 random reachable edges, the predicted
# control propagated). The shipped models reach a median position error of 0.048 m and 48.9 %
# within ε (first order), 0.040 m and 91.7 % (second order) (models/eval/*.eval.json); the targets
# leave some slack. The median error is scaled like ε_E; the share within ε is not.
declare -A TARGET_MEDIAN_ERROR_M=([first_order]=0.06 [second_order]=0.05)
declare -A TARGET_WITHIN_EPS=([first_order]=0.40 [second_order]=0.85)

# run_to FILE COMMAND...: prints the command, runs it with its stdout into FILE (--dry-run: only
# prints it).
run_to() {
  local out=$1
  shift
  echo "+ $* > ${out}" >&2
  if ((DRY_RUN == 0)); then
    "$@" > "${out}"
  fi
}

# scaled VALUE FACTOR: VALUE * FACTOR with 6 significant digits (0.05 * 1 is 0.05).
scaled() {
  awk -v v="$1" -v f="$2" 'BEGIN { printf "%.6g\n", v * f }'
}

# robot_info ARG...: "SYSTEM LONGEST_EDGE_M" of the robot of `lcplan-train robot ARG...`.
robot_info() {
  "${TRAIN}" robot "$@" --json | /usr/bin/python3 -c \
    'import json, sys; j = json.load(sys.stdin); print(j["system"], j["reach_m"])'
}

# make_model NAME SYSTEM SCALE [ROBOT_FILE]: datagen, train and eval of models/NAME.lcm with
# SYSTEM's recipe, ε_E and the median-error target times SCALE, for ROBOT_FILE (default: the
# shipped robot of SYSTEM). The eval prints the model's evaluation against the targets; a model
# that falls short of them is added to `short`.
make_model() {
  local name=$1 system=$2 scale=$3 robot_file=${4:-}
  local -a datagen_robot=(--system "${system}") train_robot=()
  if [[ -n "${robot_file}" ]]; then
    datagen_robot=(--robot "${robot_file}")
    train_robot=(--robot "${robot_file}")
  fi
  local eps_e target_m
  eps_e=$(scaled "${EPS_E_M[${system}]}" "${scale}")
  target_m=$(scaled "${TARGET_MEDIAN_ERROR_M[${system}]}" "${scale}")
  # shellcheck disable=SC2086
  run_to "${EVAL}/${name}.datagen.json" "${TRAIN}" datagen "${datagen_robot[@]}" \
    ${DATAGEN_ARGS[${system}]} --eps-e "${eps_e}" -o "${WORK}/${name}.lcd" --json
  # shellcheck disable=SC2086
  run_to "${EVAL}/${name}.train.json" "${TRAIN}" train --data "${WORK}/${name}.lcd" \
    "${train_robot[@]}" ${TRAIN_ARGS[${system}]} -o "${OUT}/${name}.lcm" \
    --curve-csv "${EVAL}/${name}.curve.csv" --curve-png "${EVAL}/${name}.curve.png" --json
  run_to "${EVAL}/${name}.eval.json" "${TRAIN}" eval --model "${OUT}/${name}.lcm" \
    --data "${WORK}/${name}.lcd" --png-dir "${EVAL}" \
    --max-median-position-error-m "${target_m}" \
    --min-within-epsilon-share "${TARGET_WITHIN_EPS[${system}]}" --json
  built+=("${OUT}/${name}.lcm")
  if ((DRY_RUN == 0)) && grep -q '"met":false' "${EVAL}/${name}.eval.json"; then
    short+=("${OUT}/${name}.lcm")
  fi
}

((DRY_RUN == 1)) || mkdir -p "${WORK}" "${EVAL}"
start=$(date +%s)
built=()
short=()
if [[ -n "${ROBOT:-}" ]]; then
  name=$(basename "${ROBOT}")
  name=${name%.*}
  if ! info=$(robot_info --robot "${ROBOT}"); then
    echo "make-models: ROBOT=${ROBOT}: not a robot file lcplan-train can use (see above)" >&2
    exit 1
  fi
  read -r system reach_m <<< "${info}"
  read -r _ shipped_reach_m <<< "$(robot_info --system "${system}")"
  scale=$(awk -v r="${reach_m}" -v s="${shipped_reach_m}" 'BEGIN { printf "%.6g\n", r / s }')
  echo "make-models: ${ROBOT}: ${system}, longest edge ${reach_m} m (${scale} x the shipped" \
    "robot's ${shipped_reach_m} m): the shipped ${system} recipe with eps_E" \
    "$(scaled "${EPS_E_M[${system}]}" "${scale}") m" >&2
  make_model "${name}" "${system}" "${scale}" "${ROBOT}"
else
  for system in first_order second_order; do
    make_model "${system}" "${system}" 1
  done
fi
((DRY_RUN == 0)) || exit 0
echo "make-models: done in $(($(date +%s) - start)) s: ${built[*]}" >&2
if ((${#short[@]} > 0)); then
  echo "make-models: WARNING: short of the targets (see its eval above): ${short[*]}" >&2
fi
