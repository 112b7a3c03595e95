#!/usr/bin/env bash
# make demo: starts lcplan-server on a free loopback port with the shipped models (models/) and
# map bundles (BUILD_DIR/maps), waits for health, plans a second-order path across Berlin_1_512
# with dirt_ma, writes demo.png, prints a summary and stops the server (SIGTERM, graceful).
#
# Usage: deploy/demo.sh [BUILD_DIR]     (default build; run from anywhere)
# Tunables (environment): DEMO_BUDGET_MS (default 5000), DEMO_MAP, DEMO_MODEL, DEMO_PLANNER,
# DEMO_PNG (default demo.png in the current directory).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="$(cd "${1:-build}" 2>/dev/null && pwd || echo "${1:-build}")"
MAP="${DEMO_MAP:-Berlin_1_512}"
MODEL="${DEMO_MODEL:-second_order}"
PLANNER="${DEMO_PLANNER:-dirt_ma}"
BUDGET_MS="${DEMO_BUDGET_MS:-5000}"
PNG="${DEMO_PNG:-demo.png}"
SERVER="$BUILD_DIR/bin/lcplan-server"
CLIENT="$BUILD_DIR/bin/lcplan"
SCEN="$ROOT/data/maps/$MAP.map.scen"

fail() { echo "demo: $*" >&2; exit 1; }

# Refuse clearly, never fake: every piece must be real and present.
[ -x "$SERVER" ] || fail "$SERVER is missing (make build builds it)"
[ -x "$CLIENT" ] || fail "$CLIENT is missing (make build)"
[ -f "$ROOT/models/$MODEL.lcm" ] || fail "models/$MODEL.lcm is missing: train the controller models first (make models)"
[ -f "$BUILD_DIR/maps/$MAP.lcmap" ] || fail "$BUILD_DIR/maps/$MAP.lcmap is missing: make build bundles data/maps/*.map (deploy/bundle-maps.sh)"
[ -f "$SCEN" ] || fail "$SCEN is missing"

LOG="$BUILD_DIR/demo-server.log"
"$SERVER" --listen 127.0.0.1:0 --models "$ROOT/models" --maps "$BUILD_DIR/maps" \
  --max-inflight 2 >"$LOG" 2>&1 &
SERVER_PID=$!
stop_server() {
  if kill -0 "$SERVER_PID" 2>/dev/null; then
    kill -TERM "$SERVER_PID"
    wait "$SERVER_PID" || true
  fi
}
trap stop_server EXIT

# The port the server bound (it logs "listening on port N" before loading artifacts).
PORT=""
for _ in $(seq 1 300); do
  PORT="$(sed -n 's/.*listening on port \([0-9][0-9]*\).*/\1/p' "$LOG" | head -n 1)"
  [ -n "$PORT" ] && break
  kill -0 "$SERVER_PID" 2>/dev/null || { cat "$LOG" >&2; fail "the server exited during start-up"; }
  sleep 0.1
done
[ -n "$PORT" ] || fail "the server did not report its port (log: $LOG)"
ADDR="127.0.0.1:$PORT"
echo "demo: lcplan-server on $ADDR (pid $SERVER_PID, log $LOG), loading models and maps..."
"$CLIENT" health --server "$ADDR" --wait-ms 120000 >/dev/null \
  || { cat "$LOG" >&2; fail "the server never became SERVING"; }
echo "demo: SERVING"

# A long problem across the map from the MovingAI scenarios: the first entry (bucket >= 100,
# start and goal >= 38 m apart) whose start and goal cells have every cell within 0.6 m free, so
# the robot's 0.3 m disc fits; the planner confirms it (a start or goal in collision would be a
# planning outcome, start_invalid / goal_invalid, and the next entry is tried).
PROBE_RESULT=""
while read -r SX SY GX GY; do
  OUT="$("$CLIENT" plan --json --server "$ADDR" --map "$MAP" --model "$MODEL" --planner "$PLANNER" \
          --start "$SX,$SY,0,0,0" --goal "$GX,$GY" --budget-ms 20 --stop-at-first-solution)" || continue
  case "$OUT" in
    *'"outcome":"start_invalid"'*|*'"outcome":"goal_invalid"'*) continue ;;
  esac
  PROBE_RESULT="$SX $SY $GX $GY"
  break
done < <(/usr/bin/python3 - "$ROOT/data/maps/$MAP.map" "$SCEN" <<'PY'
import math, sys
lines = open(sys.argv[1]).read().split("\n")
h, w = int(lines[1].split()[1]), int(lines[2].split()[1])
grid, res, clear, found = lines[4:4 + h], 0.1, 6, 0
def free(x, y):
    return all(0 <= x + dx < w and 0 <= y + dy < h and grid[y + dy][x + dx] in ".GS"
               for dy in range(-clear, clear + 1) for dx in range(-clear, clear + 1))
for line in open(sys.argv[2]).read().split("\n")[1:]:
    f = line.split()
    if len(f) < 9 or int(f[0]) < 100:
        continue
    sx, sy, gx, gy = map(int, f[4:8])
    if math.hypot(gx - sx, gy - sy) * res >= 38 and free(sx, sy) and free(gx, gy):
        print("%.2f %.2f %.2f %.2f" % ((sx + .5) * res, (h - 1 - sy + .5) * res,
                                       (gx + .5) * res, (h - 1 - gy + .5) * res))
        found += 1
        if found == 20:
            break
PY
)
[ -n "$PROBE_RESULT" ] || fail "no scenario of $MAP has a start and goal valid for the robot"
read -r SX SY GX GY <<<"$PROBE_RESULT"
THETA="$(awk -v a="$SX" -v b="$SY" -v c="$GX" -v d="$GY" 'BEGIN { printf "%.4f", atan2(d - b, c - a) }')"

echo "demo: planning $MODEL with $PLANNER on $MAP from ($SX, $SY) to ($GX, $GY), budget $BUDGET_MS ms"
JSON="$("$CLIENT" plan --json --server "$ADDR" --map "$MAP" --model "$MODEL" --planner "$PLANNER" \
         --start "$SX,$SY,$THETA,0,0" --goal "$GX,$GY" --budget-ms "$BUDGET_MS" --seed 1 \
         --map-dir "$ROOT/data/maps" --png "$PNG")"
/usr/bin/python3 - "$JSON" "$PNG" <<'PY'
import json, sys
r = json.loads(sys.argv[1])
t = r["trajectory"]
print("demo: outcome %s, cost %.1f s (lower bound %.1f s), %d controls (%d time samples drawn),"
      " %d iterations, tree %d," % (r["outcome"], r["cost_s"], r["lower_bound_s"],
                                     len(t["controls"]), len(t.get("samples", [])),
                                     r["iterations"], r["tree_size"]))
fs = r["first_solution_s"]
print("      first solution %s, %d improvements, planned %.0f ms; picture %s"
      % ("none" if fs is None else "%.0f ms (iteration %d)" % (fs * 1e3, r["first_solution_iteration"]),
         len(r["cost_trace"]), r["elapsed_s"] * 1e3, sys.argv[2]))
PY
stop_server
trap - EXIT
echo "demo: server stopped"
