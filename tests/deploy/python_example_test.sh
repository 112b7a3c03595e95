#!/usr/bin/env bash
# examples/python/lcplan_client.py against a real lcplan-server on 127.0.0.1: it must list the
# map and model, answer a Predict and plan the Berlin problem to an exact solution with its
# samples every second, using deploy/service-config.json, printing the outcome as the C++ client
# and the server's log spell it (exact_solution); a --start whose first number is negative must
# parse; a broken service config must stop it and the C++ client (which must name the file).
# Usage: python_example_test.sh BIN_DIR SOURCE_DIR BUILD_MAPS_DIR
set -euo pipefail
# shellcheck source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
setup_server_test "$@"

MODELS="$(artifact_dir models "$ROOT/models/second_order.lcm")"
MAPS="$(artifact_dir maps "$BUILD_MAPS/Berlin_1_512.lcmap")"
start_server example --models "$MODELS" --maps "$MAPS" --max-inflight 2
SERVER=$PID
EXAMPLE="$ROOT/examples/python/lcplan_client.py"

# A start whose first number is negative is a value, not an option (argparse alone refuses it).
/usr/bin/python3 - "$ROOT/examples/python" <<'PY' || fail "the example refuses --start -2,2.5,0"
import sys
sys.path.insert(0, sys.argv[1])
import lcplan_client
a = lcplan_client.parse_args(["--start", "-2,2.5,0", "--goal", "-13.5,-1", "--person",
                              "-1,2,-0.5,0", "--budget-ms", "500"])
assert (a.start, a.goal, a.person, a.budget_ms) == ("-2,2.5,0", "-13.5,-1", [-1, 2, -0.5, 0], 500), a
print("python_example_test: --start -2,2.5,0 parsed")
PY

# An iteration cap ends the search (the same plan on any machine); the budget never does.
/usr/bin/python3 "$EXAMPLE" --target "127.0.0.1:$PORT" --budget-ms 60000 --max-iterations 20000 \
  >"$WORK/out.json"
cat "$WORK/out.json"
/usr/bin/python3 - "$WORK/out.json" <<'PY'
import json, sys


def check(ok, what):
    """An explicit check (python3 -O keeps it): exits non-zero naming what failed."""
    if not ok:
        sys.exit("python_example_test: %s" % (what,))


lines = [json.loads(l) for l in open(sys.argv[1])]
check(len(lines) == 5, "%d output lines, want 5" % len(lines))
check(lines[0] == {"maps": ["Berlin_1_512"]}, lines[0])
check(lines[1] == {"models": ["second_order"]}, lines[1])
p = lines[2]["predict"]
check(len(p["control"]) == 2 and 0.5 - 1e-9 <= p["duration_s"] <= 5.0 + 1e-9, p)
plan = lines[3]["plan"]
# The outcome as the C++ client and the server's log spell it.
check(plan["outcome"] == "exact_solution", plan)
check(plan["iterations"] == 20000, plan)
check(plan["cost_s"] > 0 and plan["states"] >= 2, plan)
# The one moving obstacle (a person, radius 0.3 m, safety margin 0.1 m) was sent, and at every
# sample the robot's centre keeps more than the robot's radius (0.3 m) + the margin from it.
check(plan["obstacles"] == 1, plan)
check(plan["person_gap_m"] is not None and plan["person_gap_m"] >= 0.3 + 0.1 - 1e-9, plan)
# Samples every 1 s (the example's default): times 0, 1, 2, ..., the last at the trajectory's end.
s = lines[4]["samples"]
check(s["columns"] == ["time_s", "x_m", "y_m", "theta_rad", "v_left_mps", "v_right_mps"],
      s["columns"])
rows = s["rows"]
check(len(rows) >= 2 and all(len(r) == 6 for r in rows), rows[:3])
check([r[0] for r in rows[:-1]] == [float(k) for k in range(len(rows) - 1)], rows)
check(abs(rows[-1][0] - plan["cost_s"]) < 1e-9 and rows[-2][0] < rows[-1][0] <= rows[-2][0] + 1,
      rows[-2:])
print("python_example_test: output checked")
PY

echo '{"methodConfig": [{"name": [{"service": "lcplan.v1.Planner"}], "retryPolicy": {"maxAttempts": "many"}}]' \
  >"$WORK/broken.json"
if /usr/bin/python3 "$EXAMPLE" --target "127.0.0.1:$PORT" --service-config "$WORK/broken.json" \
  >"$WORK/broken.out" 2>&1; then
  fail "the example accepted a broken service config"
fi
grep -q 'JSON\|Expecting' "$WORK/broken.out" || { cat "$WORK/broken.out" >&2; fail "no error naming the broken JSON"; }
# The C++ client refuses the same broken file, naming it, and takes a valid one or none.
code=0
"$BIN/lcplan" maps --server "127.0.0.1:$PORT" --service-config "$WORK/broken.json" \
  >"$WORK/c.out" 2>&1 || code=$?
[ "$code" -eq 2 ] || { cat "$WORK/c.out" >&2; fail "lcplan with a broken service config exited $code, not 2"; }
grep -qF -- "--service-config $WORK/broken.json:" "$WORK/c.out" \
  || { cat "$WORK/c.out" >&2; fail "lcplan's error does not name the broken service config"; }
# A service config that parses as JSON but is not a valid one (maxAttempts must be a number >= 2):
# refused too, by both, the C++ client naming the file.
echo '{"methodConfig": [{"name": [{"service": "lcplan.v1.Planner"}], "retryPolicy": {"maxAttempts": "many", "initialBackoff": "0.1s", "maxBackoff": "1s", "backoffMultiplier": 2, "retryableStatusCodes": ["UNAVAILABLE"]}}]}' \
  >"$WORK/bad-retry.json"
/usr/bin/python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$WORK/bad-retry.json" \
  || fail "bad-retry.json should be valid JSON"
if /usr/bin/python3 "$EXAMPLE" --target "127.0.0.1:$PORT" --service-config "$WORK/bad-retry.json" \
  >"$WORK/bad-retry.out" 2>&1; then
  cat "$WORK/bad-retry.out" >&2
  fail "the example accepted a service config with an invalid retryPolicy"
fi
code=0
"$BIN/lcplan" maps --server "127.0.0.1:$PORT" --service-config "$WORK/bad-retry.json" \
  >"$WORK/c-retry.out" 2>&1 || code=$?
[ "$code" -eq 2 ] || { cat "$WORK/c-retry.out" >&2; fail "lcplan with an invalid retryPolicy exited $code, not 2"; }
grep -qF -- "--service-config $WORK/bad-retry.json:" "$WORK/c-retry.out" \
  || { cat "$WORK/c-retry.out" >&2; fail "lcplan's error does not name the invalid service config"; }
out="$("$BIN/lcplan" maps --server "127.0.0.1:$PORT" --service-config "$ROOT/deploy/service-config.json")" \
  || fail "lcplan with deploy/service-config.json failed"
grep -q Berlin_1_512 <<<"$out" || fail "lcplan with deploy/service-config.json: no Berlin_1_512 in $out"
out="$("$BIN/lcplan" maps --server "127.0.0.1:$PORT" --service-config none)" \
  || fail "lcplan --service-config none failed"
grep -q Berlin_1_512 <<<"$out" || fail "lcplan --service-config none: no Berlin_1_512 in $out"
stop_server "$SERVER"
echo "python_example_test: passed"
