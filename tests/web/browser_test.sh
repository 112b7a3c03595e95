#!/usr/bin/env bash
# `lcplan web` in a real browser: an lcplan-server on loopback with the shipped models and the
# Berlin_1_512 bundle, a tiny experiment run against it (the results view's directory), lcplan web
# in front of both, and browser_test.mjs driving Debian's chromium (headless) through the page.
# Screenshots go to SHOT_DIR. Prints the time each part took.
# Usage: browser_test.sh BIN_DIR SOURCE_DIR BUILD_MAPS_DIR SHOT_DIR
set -euo pipefail
# shellcheck source=../deploy/lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/../deploy/lib.sh"
mkdir -p "$4"
SHOTS="$(cd "$4" && pwd)"
setup_server_test "$1" "$2" "$3"
T0=$(date +%s%N)
# Seconds since $1 (date +%s%N), to 0.1 s.
since() { local ds=$((($(date +%s%N) - $1) / 100000000)); echo "$((ds / 10)).$((ds % 10))"; }

WEB_DIR="$ROOT/tests/web"
[ -d "$WEB_DIR/node_modules/playwright-core" ] ||
  fail "playwright-core is not installed in $WEB_DIR: run deploy/install-deps.sh (npm ci there)"

MODELS="$(artifact_dir models "$ROOT/models/first_order.lcm" "$ROOT/models/second_order.lcm")"
MAPS="$(artifact_dir maps "$BUILD_MAPS/Berlin_1_512.lcmap")"
start_server s --models "$MODELS" --maps "$MAPS" --no-request-log
SERVER_PID=$PID
"$BIN/lcplan" health --server "127.0.0.1:$PORT" --wait-ms 60000 >/dev/null ||
  fail "lcplan-server is not SERVING"

# The results view's experiment: 2 problems x 2 planners x 2 robots, 1.5 s each.
mkdir -p "$WORK/experiments"
cat >"$WORK/tiny.yaml" <<YAML
name: browser
map_dir: $ROOT/data/maps
maps: [Berlin_1_512]
robots: [first_order, second_order]
planners: [{name: dirt_rand, blossom: 8}, {name: dirt_ma, blossom: 8}]
seeds: 1
budget_ms: 1500
inflight: 2
problems:
  Berlin_1_512:
    - {start: [14.645340946082877, 38.348328013055607, -0.26311120449597958], goal: [15.676757848957777, 16.474066019204329], tolerance_m: 0.5, lower_bound_s: 34.08839859117635, bottleneck_clearance_m: 0.85146933794021606}
    - {start: [32.725339918505739, 45.036437553431085, 1.6655358334055164], goal: [2.2111464886322039, 44.374861539988331], tolerance_m: 0.5, lower_bound_s: 52.138497694795184, bottleneck_clearance_m: 0.76485294103622437}
YAML
"$BIN/lcplan" experiment run --server "127.0.0.1:$PORT" --config "$WORK/tiny.yaml" \
  --out "$WORK/experiments/tiny" --no-progress >"$WORK/experiment.log" 2>&1 ||
  { cat "$WORK/experiment.log" >&2; fail "the experiment did not run"; }
echo "experiment: $(wc -l <"$WORK/experiments/tiny/runs.jsonl") runs, $(since "$T0") s"

"$BIN/lcplan" web --server "127.0.0.1:$PORT" --listen 127.0.0.1:0 --map-dir "$ROOT/data/maps" \
  --experiments "$WORK/experiments" >"$WORK/web.log" 2>&1 &
SERVER_PIDS+=("$!")
URL=""
for _ in $(seq 1 300); do
  URL="$(sed -n 's|^lcplan web: \(http://127\.0\.0\.1:[0-9]*/\) .*|\1|p' "$WORK/web.log")"
  [ -n "$URL" ] && break
  sleep 0.1
done
[ -n "$URL" ] || { cat "$WORK/web.log" >&2; fail "lcplan web did not start"; }
echo "lcplan web at $URL"

B0=$(date +%s%N)
(cd "$WEB_DIR" && node browser_test.mjs "$URL" "$SHOTS" "$SERVER_PID") ||
  fail "the browser test failed (screenshots in $SHOTS)"
echo "browser part: $(since "$B0") s; whole test: $(since "$T0") s"
