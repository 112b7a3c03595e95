#!/usr/bin/env bash
# Scale-out on loopback: three lcplan-servers, one lcplan load run over all three with the
# built-in service config (round_robin, client-side health checking, retries). Mid-load, once
# the second server has answered plans, it gets SIGTERM: it leaves the rotation (NOT_SERVING),
# refuses new plans with UNAVAILABLE, lets its running plans finish (--shutdown-grace-ms) and
# exits 0. Before that, server 3's slots are held by two plans of the test's own, so that calls are
# refused for sure, then released. Required: server 3 refused at least one load call, every one of
# the client's calls ends OK (the refused ones were retried on the other servers), each server
# answered plans (its own metrics say so), and the two survivors answered the rest.
# Usage: scale_out_test.sh BIN_DIR SOURCE_DIR BUILD_MAPS_DIR
set -euo pipefail
# shellcheck source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
setup_server_test "$@"

MODELS="$(artifact_dir models "$ROOT/models/second_order.lcm")"
MAPS="$(artifact_dir maps "$BUILD_MAPS/Berlin_1_512.lcmap")"
PORTS=()
MPORTS=()
PIDS=()
for i in 1 2 3; do
  start_server "s$i" --models "$MODELS" --maps "$MAPS" --max-inflight 2 --shutdown-grace-ms 5000
  PORTS+=("$PORT")
  MPORTS+=("$MPORT")
  PIDS+=("$PID")
done
SERVERS="127.0.0.1:${PORTS[0]},127.0.0.1:${PORTS[1]},127.0.0.1:${PORTS[2]}"
PLAN_OK='grpc_server_handled_total\{[^}]*grpc_code="OK"[^}]*grpc_method="Plan"[^}]*\}'
COUNT=60

# Refusals are made sure of: before the load, two long plans of this test hold both slots of server
# 3, so every load call that round_robin sends there is refused (RESOURCE_EXHAUSTED) and must be
# retried on another server; once server 3 has refused one, the holders are cancelled (their
# clients killed) and server 3 takes its share.
HOLDERS=()
for _ in 1 2; do
  "$BIN/lcplan" plan --server "127.0.0.1:${PORTS[2]}" --map Berlin_1_512 --model second_order \
    --planner dirt_rand --start 28.35,48.65,-1.75,0,0 --goal 21.45,11.15 --budget-ms 60000 \
    --seed 2 >/dev/null 2>&1 &
  HOLDERS+=("$!")
done
for _ in $(seq 1 600); do
  [ "$(metric "${MPORTS[2]}" lcplan_inflight_plans)" -ge 2 ] 2>/dev/null && break
  sleep 0.05
done
[ "$(metric "${MPORTS[2]}" lcplan_inflight_plans)" -eq 2 ] || fail "the holders do not hold server 3"
REJECTED3='lcplan_rejected_total\{reason="capacity"\}'

# 4 calls in flight on 3 two-slot servers: round_robin spreads them; a call that finds its
# server's slots taken gets RESOURCE_EXHAUSTED and is retried after a backoff, and the two
# survivors (4 slots) still hold the whole load once server 2 is gone.
"$BIN/lcplan" load --json --server "$SERVERS" --rpc plan --concurrency 4 --count "$COUNT" \
  --map Berlin_1_512 --model second_order --planner dirt_rand --start 28.35,48.65,-1.75,0,0 \
  --goal 21.45,11.15 --budget-ms 150 --seed 1 >"$WORK/load.json" 2>"$WORK/load.err" &
LOAD=$!

# Server 3 refuses a load call, then its holders let go.
for _ in $(seq 1 600); do
  [ "$(metric "${MPORTS[2]}" "$REJECTED3")" -ge 1 ] 2>/dev/null && break
  kill -0 "$LOAD" 2>/dev/null || break
  sleep 0.02
done
REFUSED3="$(metric "${MPORTS[2]}" "$REJECTED3")"
for pid in "${HOLDERS[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
for pid in "${HOLDERS[@]}"; do wait "$pid" 2>/dev/null || true; done
[ "$REFUSED3" -ge 1 ] || { cat "$WORK/load.err" >&2; fail "server 3, its slots held, refused no load call"; }
echo "server 3 (slots held) refused $REFUSED3 load calls; holders cancelled"

# Mid-load: once server 2 has answered 3 plans.
for _ in $(seq 1 600); do
  [ "$(metric "${MPORTS[1]}" "$PLAN_OK")" -ge 3 ] 2>/dev/null && break
  kill -0 "$LOAD" 2>/dev/null || break
  sleep 0.05
done
BEFORE="$(metric "${MPORTS[1]}" "$PLAN_OK")"
[ "$BEFORE" -ge 3 ] || { cat "$WORK/load.err" >&2; fail "server 2 answered only $BEFORE plans before the load ended"; }
kill -0 "$LOAD" 2>/dev/null || fail "the load ended before server 2 could be stopped mid-load"
echo "server 2 answered $BEFORE plans; SIGTERM"
stop_server "${PIDS[1]}"
grep -q 'draining' "$WORK/s2.log" || fail "server 2 did not log its drain"

code=0
wait "$LOAD" || code=$?
cat "$WORK/load.json"
[ "$code" -eq 0 ] || { cat "$WORK/load.err" >&2; fail "lcplan load exited $code"; }
grep -q "\"count\":$COUNT," "$WORK/load.json" || fail "the load did not complete $COUNT calls"
grep -q "\"codes\":{\"OK\":$COUNT}" "$WORK/load.json" \
  || fail "some calls failed (want every one of $COUNT OK): $(cat "$WORK/load.json")"

A="$(metric "${MPORTS[0]}" "$PLAN_OK")"
C="$(metric "${MPORTS[2]}" "$PLAN_OK")"
echo "plans answered (metrics): server 1 $A, server 2 $BEFORE before its SIGTERM, server 3 $C"
[ "$A" -ge 3 ] && [ "$C" -ge 3 ] || fail "the load was not spread: server 1 $A, server 3 $C"
# Every plan was answered OK exactly once over the three servers (each logs one line per call):
# the refused attempts were retried, none was lost or answered twice.
ok_lines() { grep -cE '\] Plan .*code=OK ' "$WORK/$1.log" || true; }
N1="$(ok_lines s1)"
N2="$(ok_lines s2)"
N3="$(ok_lines s3)"
echo "plans answered (logs): $N1 + $N2 + $N3"
[ "$N1" -eq "$A" ] && [ "$N3" -eq "$C" ] || fail "logs ($N1, $N3) and metrics ($A, $C) disagree"
[ $((N1 + N2 + N3)) -eq "$COUNT" ] || fail "the servers answered $((N1 + N2 + N3)) plans OK, the client sent $COUNT"
# The refused calls (server 3's while held, and any other) were retried: each client call ended OK
# above, and the servers' logs show the refusals.
grep -qE '\] Plan .*code=RESOURCE_EXHAUSTED' "$WORK/s3.log" \
  || fail "server 3's log shows no refused plan, though its metrics counted $REFUSED3"
stop_server "${PIDS[0]}"
stop_server "${PIDS[2]}"
echo "scale_out_test: passed"
