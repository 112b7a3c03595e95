#!/usr/bin/env bash
# lcplan experiment end to end on loopback: two lcplan-servers (one plan slot each), a tiny
# config (2 problems, 2 planners, 2 seeds, 200 ms, both robots: 16 runs). Once the second server
# has answered plans it gets SIGKILL, mid-run (both slots are busy all along); the experiment
# still completes on the first with every run in runs.jsonl exactly once and every trajectory
# passing the client's independent check. Then: a second run into the same directory makes no
# run; a changed config is refused; the report writes the tables and the figures; the OMPL
# benchmark logs load into ompl_benchmark_statistics' database with every run.
# Usage: experiment_e2e_test.sh BIN_DIR SOURCE_DIR BUILD_MAPS_DIR
set -euo pipefail
# shellcheck source=../deploy/lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/../deploy/lib.sh"
setup_server_test "$@"
PY=/usr/bin/python3

MODELS="$(artifact_dir models "$ROOT/models/first_order.lcm" "$ROOT/models/second_order.lcm")"
MAPS="$(artifact_dir maps "$BUILD_MAPS/Berlin_0_256.lcmap")"
start_server s1 --models "$MODELS" --maps "$MAPS" --max-inflight 1
P1=$PORT
start_server s2 --models "$MODELS" --maps "$MAPS" --max-inflight 1
P2=$PORT
PID2=$PID
M2=$MPORT
SERVERS="127.0.0.1:$P1,127.0.0.1:$P2"

# Problems from lcplan-plan-bench --maps data/maps --map Berlin_0_256 --problems 2
#   --min-separation-m 10 --problems-yaml FILE (the benchmark's seeded generator, seed 1).
write_config() {
  cat >"$WORK/$1" <<YAML
name: e2e
map_dir: $ROOT/data/maps
maps: [Berlin_0_256]
robots: [first_order, second_order]
planners: [{name: dirt_rand, blossom: 8}, {name: dirt_ma, blossom: 8}]
seeds: 2
budget_ms: $2
inflight: 2
problems:
  Berlin_0_256:
    - {start: [20.229261591532172, 10.04861263156697, 0.18810166468524736], goal: [10.198285111432293, 4.873141990388719], tolerance_m: 0.5, lower_bound_s: 15.307666829988483, bottleneck_clearance_m: 0.43011626601219177}
    - {start: [16.362669959252869, 22.518218776715543, 1.6655358334055164], goal: [1.1055732443161019, 22.187430769994165], tolerance_m: 0.5, lower_bound_s: 21.263916438031309, bottleneck_clearance_m: 0.73824113607406616}
YAML
}
write_config tiny.yaml 200
write_config changed.yaml 300
OUT="$WORK/out"
RUNS=16

"$BIN/lcplan" experiment run --server "$SERVERS" --config "$WORK/tiny.yaml" --out "$OUT" --json \
  --ompl-log "$OUT/ompl.log" >"$WORK/run1.json" 2>"$WORK/run1.err" &
RUN=$!
ok_plans() { grep -cE '\] Plan .*code=OK ' "$WORK/$1.log" || true; }
# Mid-run: server 2 has answered a plan and is planning one now (its in-flight gauge says so).
inflight2() { metric "$M2" lcplan_inflight_plans; }
planning=0
for _ in $(seq 1 1000); do
  if [ "$(ok_plans s2)" -ge 1 ] && [ "$(inflight2)" -ge 1 ]; then
    planning=1
    break
  fi
  kill -0 "$RUN" 2>/dev/null || break
  sleep 0.01
done
[ "$planning" -eq 1 ] || { cat "$WORK/run1.err" >&2; fail "server 2 was never seen planning after answering a plan"; }
kill -0 "$RUN" 2>/dev/null || fail "the experiment ended before server 2 could be killed"
kill -KILL "$PID2"
echo "server 2 answered $(ok_plans s2) plans and was planning one; SIGKILL"
code=0
wait "$RUN" || code=$?
cat "$WORK/run1.json"
[ "$code" -eq 0 ] || { cat "$WORK/run1.err" >&2; fail "experiment run exited $code"; }

# Every run exactly once, each answered, each trajectory passing the independent check.
$PY - "$OUT/runs.jsonl" "$RUNS" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
want = int(sys.argv[2])
keys = [l["key"] for l in lines]
assert len(lines) == want, f"{len(lines)} lines, want {want}"
assert len(set(keys)) == want, f"duplicate keys: {len(set(keys))} unique of {len(keys)}"
for l in lines:
    if l["check"]["verdict"] != "valid":
        sys.exit(f"{l['key']}: trajectory check {l['check']}")
    if l["request"]["budget_ms"] != 200 or "statistics" not in l or not l["trajectory_fnv1a64"]:
        sys.exit(f"{l['key']}: incomplete line {l}")
print("runs.jsonl:", want, "runs, each once;", sum(l["solved"] for l in lines), "solved;",
      sum(l["attempts"] > 1 for l in lines), "retried")
PY
grep -q '"runs_made":16' "$WORK/run1.json" || fail "first run did not make all 16 runs"

# Resume: nothing new to make (only server 1 is left).
"$BIN/lcplan" experiment run --server "127.0.0.1:$P1" --config "$WORK/tiny.yaml" --out "$OUT" \
  --json >"$WORK/run2.json" 2>"$WORK/run2.err" || { cat "$WORK/run2.err" >&2; fail "resume failed"; }
grep -q '"runs_made":0' "$WORK/run2.json" || fail "the resumed run made runs: $(cat "$WORK/run2.json")"
[ "$(wc -l <"$OUT/runs.jsonl")" -eq "$RUNS" ] || fail "runs.jsonl changed on resume"

# A changed config is refused, naming what changed, and nothing is appended.
code=0
"$BIN/lcplan" experiment run --server "127.0.0.1:$P1" --config "$WORK/changed.yaml" --out "$OUT" \
  >"$WORK/run3.out" 2>"$WORK/run3.err" || code=$?
[ "$code" -eq 2 ] || fail "a changed config gave exit $code, want 2"
grep -q 'different config (differs in: budget_ms)' "$WORK/run3.err" \
  || fail "unclear refusal: $(cat "$WORK/run3.err")"
[ "$(wc -l <"$OUT/runs.jsonl")" -eq "$RUNS" ] || fail "runs.jsonl changed by the refused run"

# A planner parameter the planner does not declare stops the experiment at its first run, named
# by the server; nothing is measured with the default instead.
sed 's/{name: dirt_ma, blossom: 8}/{name: dirt_ma, blossom: 8, params: {use_prunning: 0}}/' \
  "$WORK/tiny.yaml" >"$WORK/bogus.yaml"
code=0
"$BIN/lcplan" experiment run --server "127.0.0.1:$P1" --config "$WORK/bogus.yaml" \
  --out "$WORK/bogus-out" >"$WORK/run4.out" 2>"$WORK/run4.err" || code=$?
[ "$code" -ne 0 ] || fail "an undeclared planner parameter ran: $(cat "$WORK/run4.out")"
grep -q "unknown parameter 'use_prunning' for planner dirt_ma" "$WORK/run4.err" \
  || fail "unclear refusal of an undeclared parameter: $(cat "$WORK/run4.err")"
if [ -s "$WORK/bogus-out/runs.jsonl" ] && grep -q '"planner":"dirt_ma"' "$WORK/bogus-out/runs.jsonl"; then
  fail "a dirt_ma run was recorded despite its undeclared parameter"
fi
$PY - "$OUT/runs.jsonl" <<'PY'
import json, sys
for l in map(json.loads, open(sys.argv[1])):
    assert l["params"] == {}, f"{l['key']}: params {l['params']}, want {{}}"
PY

# The report: tables per robot and the figures (PNG and SVG).
"$BIN/lcplan" experiment report --in "$OUT" --map-dir "$ROOT/data/maps" >"$WORK/report.md" \
  2>"$WORK/report.err" || { cat "$WORK/report.err" >&2; fail "report failed"; }
for robot in first_order second_order; do
  grep -q "^### $robot" "$OUT/results.md" || fail "no $robot section in results.md"
  for f in "${robot}_results.png" "${robot}_results.svg" "${robot}_paths.png" "${robot}_paths.svg"; do
    [ -s "$OUT/$f" ] || fail "report did not write $f"
  done
done
grep -qE '^\| dirt_ma_b8 \| [0-9]+/4 \|' "$OUT/results.md" || fail "no dirt_ma_b8 row: $(cat "$OUT/results.md")"

# OMPL's own script reads the benchmark logs: every run lands in its database.
if command -v ompl_benchmark_statistics >/dev/null; then
  ompl_benchmark_statistics -d "$WORK/bench.db" "$OUT"/ompl_*.log >"$WORK/ompl.out" 2>&1 \
    || { cat "$WORK/ompl.out" >&2; fail "ompl_benchmark_statistics failed"; }
  n="$($PY -c "import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); print(c.execute('select count(*) from runs').fetchone()[0], c.execute('select count(*) from experiments').fetchone()[0], c.execute('select count(distinct name) from plannerConfigs').fetchone()[0])" "$WORK/bench.db")"
  [ "$n" = "$RUNS 2 2" ] || fail "ompl_benchmark_statistics database: runs experiments planners = $n, want $RUNS 2 2"
  echo "ompl_benchmark_statistics: $n (runs, experiments, planners)"
else
  echo "note: ompl_benchmark_statistics (ompl-demos) not installed; the OMPL log was not read back"
fi
echo "experiment_e2e_test: passed"
