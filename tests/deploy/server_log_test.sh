#!/usr/bin/env bash
# The server's log as people read it: without --metrics-listen the start-up line says metrics are
# off (not "metrics on port 0"); a plan's request line spells its outcome as the client and the
# metrics do (outcome=exact_solution, never outcome=OUTCOME_...). One server on 127.0.0.1.
# Usage: server_log_test.sh BIN_DIR SOURCE_DIR BUILD_MAPS_DIR
set -euo pipefail
# shellcheck source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
setup_server_test "$@"

MODELS="$(artifact_dir models "$ROOT/models/first_order.lcm")"
MAPS="$(artifact_dir maps "$BUILD_MAPS/Berlin_0_256.lcmap")"
LOG="$WORK/server.log"
"$BIN/lcplan-server" --listen 127.0.0.1:0 --models "$MODELS" --maps "$MAPS" >"$LOG" 2>&1 &
SERVER_PIDS+=("$!")
PORT=""
for _ in $(seq 1 600); do
  grep -q 'maps loaded in' "$LOG" && PORT="$(sed -n 's/.*listening on port \([0-9][0-9]*\).*/\1/p' "$LOG" | head -n 1)"
  [ -n "$PORT" ] && break
  kill -0 "${SERVER_PIDS[0]}" 2>/dev/null || { cat "$LOG" >&2; fail "lcplan-server exited at start-up"; }
  sleep 0.1
done
[ -n "$PORT" ] || { cat "$LOG" >&2; fail "lcplan-server did not finish loading in 60 s"; }
cat "$LOG"
grep -q 'metrics on port' "$LOG" && fail "without --metrics-listen the log names a metrics port"
grep -q 'maps loaded in .* s; metrics off (no --metrics-listen)' "$LOG" \
  || fail "the start-up line does not say metrics are off"
echo "ok: metrics off, said so"

# The first problem of tests/client/experiment_e2e_test.sh (Berlin_0_256), ended by its first
# exact solution (or the budget: the outcome's spelling is what matters).
out="$("$BIN/lcplan" plan --json --server "127.0.0.1:$PORT" --map Berlin_0_256 --model first_order \
  --planner dirt_ma --start 20.2293,10.0486,0.1881 --goal 10.1983,4.8731 --budget-ms 5000 --seed 1 \
  --stop-at-first-solution)" || fail "the plan failed: $out"
outcome="$(sed -n 's/.*"outcome":"\([a-z_]*\)".*/\1/p' <<<"$out")"
[ -n "$outcome" ] || fail "no outcome in the client's answer: $out"
for _ in $(seq 1 50); do grep -q '\] Plan ' "$LOG" && break; sleep 0.1; done
line="$(grep '\] Plan ' "$LOG" | head -n 1)"
echo "$line"
grep -q "outcome=OUTCOME_" <<<"$line" && fail "the log spells the outcome as the enum: $line"
grep -q " outcome=$outcome " <<<"$line" || fail "the log's outcome is not the client's ($outcome): $line"
echo "server_log_test: passed (outcome=$outcome in both)"
