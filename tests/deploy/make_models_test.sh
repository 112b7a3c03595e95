#!/usr/bin/env bash
# `make models ROBOT=FILE` gets the shipped recipe, and the training says how far it is:
#   1. deploy/make-models.sh --dry-run: a copy of robots/first_order.yaml (and of
#      second_order.yaml) resolves to exactly the commands of the shipped model of its system
#      (datagen, train and eval options, targets), but for --robot FILE and the file's stem; a
#      robot with twice the shipped top speed gets ε_E and the median-error target doubled; a
#      misspelt robot file is refused naming the key; a dry run writes nothing.
#   2. lcplan-train train prints a progress line per epoch (--progress-interval-s 0) with the
#      epoch, losses, elapsed time and ETA when stderr is not a terminal, and by default at least
#      the first and the last epoch.
#   3. lcplan-train eval with targets prints the summary, and a WARNING only when a target is
#      missed (also in its JSON: target_check.met).
#
# Usage: make_models_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
ROOT="$(cd "$1" && pwd)"
BUILD="$(cd "$2" && pwd)"
TRAIN="${BUILD}/bin/lcplan-train"
WORK="$(mktemp -d)"
trap 'rm -rf "${WORK}"' EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# The "+ COMMAND" lines of a dry run (ROBOT from the environment).
recipe() {
  bash "${ROOT}/deploy/make-models.sh" --dry-run "${BUILD}" 2>&1 >/dev/null | grep '^+ '
}

# 1. The recipe.
shipped="$(ROBOT='' recipe)"
[[ "$(grep -c . <<< "${shipped}")" == 6 ]] || fail "shipped dry run: not 6 commands:
${shipped}"
for system in first_order second_order; do
  cp "${ROOT}/robots/${system}.yaml" "${WORK}/${system}_copy.yaml"
  copy="$(ROBOT="${WORK}/${system}_copy.yaml" recipe)"
  # The robot file's commands, with --system for --robot FILE and the shipped file names.
  as_shipped="$(sed -e "s| --robot ${WORK}/${system}_copy.yaml| --system ${system}|" \
                    -e "/ train /s| --system ${system}||" \
                    -e "s|${system}_copy|${system}|g" <<< "${copy}")"
  expected="$(grep -E "/${system}\.(lcd|lcm) " <<< "${shipped}")"
  [[ "$(grep -c . <<< "${expected}")" == 3 ]] || fail "no shipped ${system} commands:
${shipped}"
  [[ "${as_shipped}" == "${expected}" ]] || fail "a copy of robots/${system}.yaml does not get \
the shipped ${system} recipe:
got:
${copy}
expected (but for --robot FILE):
${expected}"
  grep -q -- "--robot ${WORK}/${system}_copy.yaml" <<< "${copy}" || fail "no --robot in:
${copy}"
done
grep -q -- '--eps-e 0.05 ' <<< "${shipped}" || fail "first order eps_E is not 0.05 m"

sed 's/^wheel_speed_max_mps: 0.7 /wheel_speed_max_mps: 1.4 /' "${ROOT}/robots/first_order.yaml" \
  > "${WORK}/fast.yaml"
grep -q '^wheel_speed_max_mps: 1.4 ' "${WORK}/fast.yaml" || fail "could not edit the top speed"
fast="$(ROBOT="${WORK}/fast.yaml" recipe)"
grep -q -- '--eps-e 0.1 ' <<< "${fast}" || fail "twice the top speed: eps_E not 0.1 m:
${fast}"
grep -q -- '--max-median-position-error-m 0.12 ' <<< "${fast}" ||
  fail "twice the top speed: median error target not 0.12 m:
${fast}"
grep -q -- '--controls 1200000 .*--seed 1' <<< "${fast}" || fail "fast robot: not the recipe"

sed 's/^track_width_m:/track_widht_m:/' "${ROOT}/robots/first_order.yaml" > "${WORK}/bad.yaml"
if err="$(ROBOT="${WORK}/bad.yaml" bash "${ROOT}/deploy/make-models.sh" --dry-run "${BUILD}" \
  2>&1 >/dev/null)"; then
  fail "a misspelt robot file was accepted"
fi
grep -q 'track_widht_m' <<< "${err}" || fail "the error does not name the key: ${err}"
grep -q 'make-models: ROBOT=' <<< "${err}" || fail "the error does not name ROBOT: ${err}"
for f in "${ROOT}"/models/first_order_copy* "${ROOT}"/models/eval/first_order_copy* \
  "${ROOT}"/models/eval/fast.*; do
  [[ ! -e "${f}" ]] || fail "the dry run wrote ${f}"
done

# 2. Training progress on a tiny dataset (stderr is a file here, not a terminal).
"${TRAIN}" datagen --system first_order --controls 3000 --threads 1 --seed 3 \
  -o "${WORK}/tiny.lcd" --json > /dev/null 2> "${WORK}/datagen.err"
grep -q '^datagen: 100.0%' "${WORK}/datagen.err" || fail "datagen: no progress line:
$(cat "${WORK}/datagen.err")"
"${TRAIN}" train --data "${WORK}/tiny.lcd" -o "${WORK}/tiny.lcm" --epochs 6 --hidden 8 \
  --progress-interval-s 0 --json > "${WORK}/train.json" 2> "${WORK}/train.err"
for e in 1 2 3 4 5 6; do
  grep -Eq "^train: .*epoch ${e}/6 train [0-9.e+-]+ val [0-9.e+-]+ .*elapsed, ETA <= " \
    "${WORK}/train.err" || fail "no progress line for epoch ${e}/6:
$(cat "${WORK}/train.err")"
done
[[ "$(grep -c '^train: ' "${WORK}/train.err")" == 6 ]] || fail "not one line per epoch:
$(cat "${WORK}/train.err")"
"${TRAIN}" train --data "${WORK}/tiny.lcd" -o "${WORK}/tiny.lcm" --epochs 6 --hidden 8 \
  --json > /dev/null 2> "${WORK}/train_default.err"
grep -q 'epoch 1/6 ' "${WORK}/train_default.err" || fail "default: no first epoch line"
grep -q 'epoch 6/6 ' "${WORK}/train_default.err" || fail "default: no last epoch line"

# 3. The evaluation against targets.
"${TRAIN}" eval --model "${WORK}/tiny.lcm" --data "${WORK}/tiny.lcd" --targets 200 \
  --max-median-position-error-m 0.001 --min-within-epsilon-share 0.99 --json \
  > "${WORK}/strict.json" 2> "${WORK}/strict.err"
grep -q '^WARNING: .*tiny.lcm falls short of its targets: median position error' \
  "${WORK}/strict.err" || fail "strict targets: no WARNING:
$(cat "${WORK}/strict.err")"
grep -q 'within epsilon .*MISSED' "${WORK}/strict.err" || fail "strict: within eps not MISSED"
grep -q '"target_check":{.*"met":false}' "${WORK}/strict.json" || fail "strict: JSON:
$(cat "${WORK}/strict.json")"
"${TRAIN}" eval --model "${WORK}/tiny.lcm" --data "${WORK}/tiny.lcd" --targets 200 \
  --max-median-position-error-m 100 --min-within-epsilon-share 0 --json \
  > "${WORK}/lax.json" 2> "${WORK}/lax.err"
grep -q 'median position error .* ok' "${WORK}/lax.err" || fail "lax targets: no summary:
$(cat "${WORK}/lax.err")"
if grep -q WARNING "${WORK}/lax.err"; then fail "lax targets: a WARNING"; fi
grep -q '"met":true' "${WORK}/lax.json" || fail "lax: JSON: $(cat "${WORK}/lax.json")"
echo "make_models_test: ok"
