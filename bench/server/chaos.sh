#!/usr/bin/env bash
# Chaos run: three lcplan-servers on 127.0.0.1, an open-loop plan load over all three
# (`lcplan load --server a,b,c`: round_robin with the default service config's retries, and
# --max-attempts 20: a call refused with UNAVAILABLE or RESOURCE_EXHAUSTED is sent again with
# backoff within its deadline), and the second server SIGKILLed mid-load and restarted on the same
# port. While it is down the two others run at capacity and refuse some calls at once; the
# client's backoff spreads those over the seconds until a slot is free. Prints one JSON line: the
# load's status codes, the failed calls (which must be at most those in flight on the killed
# server), whether the restarted server became SERVING, and the plans it handled after restart.
# Bounded: the load stops after --duration-s; every process started here is stopped on exit.
#
# Usage: bench/server/chaos.sh [BUILD_DIR] [RATE_RPS] [DURATION_S]
set -euo pipefail
build_dir=${1:-build}
rate=${2:-20}
duration=${3:-20}
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="$build_dir/bin"
map=Berlin_1_512
work=$(mktemp -d)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -9 "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
mkdir -p "$work/models" "$work/maps"
cp "$root/models/second_order.lcm" "$work/models/"  # copies: links out are refused
cp "$build_dir/maps/$map.lcmap" "$work/maps/"

base=$((20000 + (RANDOM % 2000) * 10))
port() { echo $((base + $1)); }
start_server() {  # start_server I: server I on port base+I, metrics on base+5+I
  "$bin/lcplan-server" --listen "127.0.0.1:$(port "$1")" --metrics-listen "127.0.0.1:$(port $((5 + $1)))" \
    --models "$work/models" --maps "$work/maps" --max-inflight 2 > "$work/server$1.log" 2>&1 &
  pids[$1]=$!
}
wait_serving() {
  "$bin/lcplan" health --server "127.0.0.1:$(port "$1")" --wait-ms 60000 > /dev/null
}
plans_handled() {  # Plan calls server I answered OK, from its /metrics
  curl -s "http://127.0.0.1:$(port $((5 + $1)))/metrics" |
    sed -n 's/^grpc_server_handled_total{.*grpc_code="OK".*grpc_method="Plan".*} \(.*\)$/\1/p' |
    awk '{s += $1} END {print s + 0}'
}
for i in 0 1 2; do start_server "$i"; done
for i in 0 1 2; do wait_serving "$i"; done
servers="127.0.0.1:$(port 0),127.0.0.1:$(port 1),127.0.0.1:$(port 2)"

"$bin/lcplan" load --server "$servers" --rpc plan --rate "$rate" --duration-s "$duration" --json \
  --max-attempts 20 \
  --map "$map" --model second_order --planner dirt_ma --start 28.35,48.65,-1.75,0,0 \
  --goal 21.45,11.15 --budget-ms 200 > "$work/load.json" 2> "$work/load.err" &
load_pid=$!
sleep $((duration / 4))
kill -9 "${pids[1]}"
wait "${pids[1]}" 2>/dev/null || true
killed_at=$(date +%s.%N)
sleep 2
start_server 1
serving=true
wait_serving 1 || serving=false
restarted_at=$(date +%s.%N)
wait "$load_pid" || true
after=$(plans_handled 1)
/usr/bin/python3 - "$work/load.json" "$rate" "$serving" "$after" "$killed_at" "$restarted_at" <<'PY'
import json, sys
report = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
codes = report.get("codes", {})
count = sum(codes.values())
failed = count - codes.get("OK", 0)
rate = float(sys.argv[2])
# Calls in flight on one of three servers at the kill: rate/3 calls per second, each ~0.2 s.
in_flight_bound = max(1, round(rate / 3 * 0.25 + 0.5)) * 2
print(json.dumps({
    "calls": count, "codes": codes, "failed": failed,
    "failed_share": failed / count if count else 0,
    "in_flight_bound": in_flight_bound, "failed_within_bound": failed <= in_flight_bound,
    "restarted_serving": sys.argv[3] == "true",
    "restarted_plans_ok": int(float(sys.argv[4])),
    "down_s": float(sys.argv[6]) - float(sys.argv[5]),
    "retries": report.get("retries", 0),
    "errors": report.get("errors", {}),
}))
PY
