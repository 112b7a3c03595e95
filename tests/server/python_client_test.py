#!/usr/bin/python3
"""Any-language check of lcplan-server: a Python gRPC client calls Health, ListMaps, ListModels,
Predict, Plan and PlanStream, with deadlines (and lists the services through server reflection).
Every check raises AssertionError through check(), so `python3 -O` runs them all too.

Stubs are generated at test time into a temporary directory: the service stub with
grpc_tools.protoc, the messages with the system protoc. (Debian's python3-grpc-tools 1.14 bundles
a protoc that predates proto3 `optional`, so it gets a copy of planner.proto with the `optional`
labels removed; the service stub only names the message classes, which come from the system
protoc 3.21 and keep field presence.)

Starts lcplan-server on 127.0.0.1 (port 0, read back from its log) with one model and one map,
and stops it with SIGTERM, which must exit 0.
"""
import argparse
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time


GRPC_PROTO_DIR = "/usr/share/grpc-proto"
# Plans whose result matters end at an iteration cap under a long budget, never by the clock.
LONG_BUDGET_MS = 60000
MAX_ITERATIONS = 1500


def check(condition, message=""):
    """An assertion that `python3 -O` keeps."""
    if not condition:
        raise AssertionError(message)


def check_reflection(channel):
    import reflection_v1alpha_pb2 as reflection_pb2
    import reflection_v1alpha_pb2_grpc as reflection_pb2_grpc
    stub = reflection_pb2_grpc.ServerReflectionStub(channel)
    request = reflection_pb2.ServerReflectionRequest(list_services="")
    names = set()
    for response in stub.ServerReflectionInfo(iter([request]), timeout=10):
        names.update(s.name for s in response.list_services_response.service)
    check("lcplan.v1.Planner" in names and "grpc.health.v1.Health" in names, names)


def generate_stubs(proto_dir, out_dir):
    from grpc_tools import protoc
    proto = os.path.join(proto_dir, "lcplan", "v1", "planner.proto")
    stripped_root = os.path.join(out_dir, "stripped")
    os.makedirs(os.path.join(stripped_root, "lcplan", "v1"))
    with open(proto) as f:
        text = re.sub(r"^(\s*)optional\s+", r"\1", f.read(), flags=re.M)
    with open(os.path.join(stripped_root, "lcplan", "v1", "planner.proto"), "w") as f:
        f.write(text)
    gen = os.path.join(out_dir, "gen")
    os.makedirs(gen)
    rc = protoc.main(["grpc_tools.protoc", "-I" + stripped_root, "--grpc_python_out=" + gen,
                      os.path.join(stripped_root, "lcplan", "v1", "planner.proto")])
    check(rc == 0, "grpc_tools.protoc failed")
    subprocess.run(["protoc", "-I" + proto_dir, "--python_out=" + gen, proto], check=True)
    # Server reflection (grpc.reflection.v1alpha, what gRPC 1.51 serves), from Debian's grpc-proto,
    # copied to a top-level file name so its module does not collide with the grpc package.
    refl = os.path.join(out_dir, "refl")
    os.makedirs(refl)
    with open(os.path.join(GRPC_PROTO_DIR, "grpc", "reflection", "v1alpha", "reflection.proto")) as f:
        text = f.read()
    with open(os.path.join(refl, "reflection_v1alpha.proto"), "w") as f:
        f.write(text)
    rc = protoc.main(["grpc_tools.protoc", "-I" + refl, "--python_out=" + gen,
                      "--grpc_python_out=" + gen, os.path.join(refl, "reflection_v1alpha.proto")])
    check(rc == 0, "grpc_tools.protoc failed on reflection.proto")
    # The health service, from Debian's grpc-proto as well, copied the same way.
    with open(os.path.join(GRPC_PROTO_DIR, "grpc", "health", "v1", "health.proto")) as f:
        text = f.read()
    with open(os.path.join(refl, "health_v1.proto"), "w") as f:
        f.write(text)
    rc = protoc.main(["grpc_tools.protoc", "-I" + refl, "--python_out=" + gen,
                      "--grpc_python_out=" + gen, os.path.join(refl, "health_v1.proto")])
    check(rc == 0, "grpc_tools.protoc failed on health.proto")
    sys.path.insert(0, gen)


def check_health(channel):
    import health_v1_pb2 as health_pb2
    import health_v1_pb2_grpc as health_pb2_grpc
    stub = health_pb2_grpc.HealthStub(channel)
    for name in ("", "lcplan.v1.Planner"):
        status = stub.Check(health_pb2.HealthCheckRequest(service=name), timeout=10).status
        check(status == health_pb2.HealthCheckResponse.SERVING, (name, status))
    import grpc
    try:
        stub.Check(health_pb2.HealthCheckRequest(service="no.such.Service"), timeout=10)
        raise AssertionError("unknown service answered")
    except grpc.RpcError as e:
        check(e.code() == grpc.StatusCode.NOT_FOUND, e)


def check_stream(stub, pb, req, resp):
    """PlanStream of the request Plan answered with `resp`: strictly decreasing improvements, then
    one final message equal to Plan's answer (same seed, same iteration cap: same search)."""
    messages = list(stub.PlanStream(req, timeout=120))
    check(len(messages) >= 2, messages)
    improvements = [m.improvement for m in messages[:-1]]
    check(all(m.HasField("improvement") for m in messages[:-1]), "improvements first")
    check(messages[-1].HasField("final"), "the final message is the last")
    final = messages[-1].final
    costs = [i.sample.cost_s for i in improvements]
    check(all(b < a for a, b in zip(costs, costs[1:])), costs)
    check(costs[-1] == final.statistics.cost_s, (costs[-1], final.statistics.cost_s))
    check(final.trajectory == resp.trajectory, "stream and Plan trajectories differ")
    check(final.outcome == resp.outcome and final.seed == resp.seed, final)


def check_deadlines(stub, pb, grpc, req):
    """A deadline inside the server's 10 ms margin is DEADLINE_EXCEEDED; a deadline shorter than
    the budget cuts the budget to the deadline less the margin."""
    try:
        stub.Plan(req, timeout=0.005)
        raise AssertionError("a 5 ms deadline was planned")
    except grpc.RpcError as e:
        check(e.code() == grpc.StatusCode.DEADLINE_EXCEEDED, e)
    cut = pb.PlanRequest()
    cut.CopyFrom(req)
    cut.max_iterations = 0
    cut.budget_ms = 5000
    resp = stub.Plan(cut, timeout=0.5)
    budget = resp.statistics.effective_budget_ms
    # gRPC sends the deadline rounded up to whole units (2 ms slack); the time the call took to
    # reach the server is taken off too.
    check(100 < budget <= 500 - 10 + 2, budget)


def start_server(binary, models, maps, model, map_name, tmp):
    mdir = os.path.join(tmp, "models")
    bdir = os.path.join(tmp, "maps")
    os.makedirs(mdir)
    os.makedirs(bdir)
    for src, dst in ((os.path.join(models, model + ".lcm"), mdir),
                     (os.path.join(maps, map_name + ".lcmap"), bdir)):
        if not os.path.exists(src):
            sys.exit("missing test artifact %s (make models / make build)" % src)
        shutil.copy(src, dst)
    proc = subprocess.Popen([binary, "--listen", "127.0.0.1:0", "--models", mdir, "--maps", bdir,
                             "--max-inflight", "2"],
                            stderr=subprocess.PIPE, text=True)
    port = None
    deadline = time.time() + 60
    lines = []
    while time.time() < deadline:
        line = proc.stderr.readline()
        if not line:
            break
        lines.append(line)
        m = re.search(r"listening on port (\d+)", line)
        if m:
            port = int(m.group(1))
        if "SERVING" in line:
            break
    if port is None or proc.poll() is not None:
        proc.kill()
        sys.exit("server did not start:\n" + "".join(lines))
    # Keep draining the log so the server never blocks on a full pipe.
    threading.Thread(target=lambda: [None for _ in proc.stderr], daemon=True).start()
    return proc, port


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", required=True)
    ap.add_argument("--proto-dir", required=True)
    ap.add_argument("--models", required=True)
    ap.add_argument("--maps", required=True)
    ap.add_argument("--model", default=os.environ.get("LCPLAN_TEST_MODEL", "second_order"))
    ap.add_argument("--map", default=os.environ.get("LCPLAN_TEST_MAP", "Berlin_0_256"))
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        generate_stubs(args.proto_dir, tmp)
        import grpc
        from lcplan.v1 import planner_pb2 as pb
        from lcplan.v1 import planner_pb2_grpc as pb_grpc

        proc, port = start_server(args.server, args.models, args.maps, args.model, args.map, tmp)
        print("server on port %d" % port, flush=True)
        try:
            channel = grpc.insecure_channel("127.0.0.1:%d" % port)
            stub = pb_grpc.PlannerStub(channel)
            check_reflection(channel)

            check_health(channel)

            maps = stub.ListMaps(pb.ListMapsRequest(), timeout=10).maps
            check([m.name for m in maps] == [args.map], maps)
            info = maps[0]
            check(info.width_cells > 0 and info.resolution_m > 0 and info.radius_m > 0, info)
            check(abs(info.width_m - info.width_cells * info.resolution_m) < 1e-9, info)

            models = stub.ListModels(pb.ListModelsRequest(), timeout=10).models
            check([m.name for m in models] == [args.model], models)
            dim = len(models[0].state_names)
            check(dim in (3, 5), dim)

            # Predict: a waypoint 1 m ahead; the reached state must be finite and the reported
            # error consistent with it.
            state = [info.width_m / 2, info.height_m / 2, 0.0] + [0.0] * (dim - 3)
            waypoint = [state[0] + 1.0, state[1], 0.0] + [0.0] * (dim - 3)
            q = pb.PredictQuery(state=pb.State(values=state), waypoint=pb.State(values=waypoint))
            preds = stub.Predict(pb.PredictRequest(model=args.model, queries=[q, q]),
                                 timeout=10).predictions
            check(len(preds) == 2, preds)
            p = preds[0]
            check(len(p.control.values) == 2 and len(p.reached.values) == dim, p)
            check(models[0].t_min_s - 1e-9 <= p.duration_s <= models[0].t_max_s + 1e-9, p)
            err = math.hypot(p.reached.values[0] - waypoint[0], p.reached.values[1] - waypoint[1])
            check(abs(err - p.position_error_m) < 1e-6, (err, p.position_error_m))

            # Plan: look for a start and a goal 3 m apart that dirt_ma with seed 3 and an
            # iteration cap solves (a start or goal in collision is an outcome, OK), bounded to
            # 40 tries; then plan it again: the same seed and cap give the same answer.
            def request(sx, sy):
                return pb.PlanRequest(
                    map=args.map, model=args.model, planner="dirt_ma",
                    start=pb.State(values=[sx, sy, 0.0] + [0.0] * (dim - 3)),
                    goal=pb.Goal(x_m=sx + 3.0, y_m=sy, tolerance_m=0.5),
                    budget_ms=LONG_BUDGET_MS, max_iterations=MAX_ITERATIONS, seed=3)
            req, first = None, None
            for k in range(40):
                sx = info.width_m * (0.1 + 0.8 * ((k * 7) % 40) / 40.0)
                sy = info.height_m * (0.1 + 0.8 * ((k * 13) % 40) / 40.0)
                probe = stub.Plan(request(sx, sy), timeout=120)
                if probe.outcome == pb.OUTCOME_EXACT_SOLUTION:
                    req, first = request(sx, sy), probe
                    break
            check(req is not None, "no solvable start/goal pair found")
            resp = stub.Plan(req, timeout=120)
            check(resp.seed == 3, resp.seed)
            check(resp.outcome == pb.OUTCOME_EXACT_SOLUTION, resp)
            check(resp.trajectory == first.trajectory, "the replay differs")
            check(resp.statistics.iterations == MAX_ITERATIONS, resp.statistics)
            t = resp.trajectory
            check(len(t.states) == len(t.controls) + 1 == len(t.durations_s) + 1, t)
            check(abs(sum(t.durations_s) - resp.statistics.cost_s) < 1e-6, resp.statistics)
            end = t.states[-1].values
            check(math.hypot(end[0] - req.goal.x_m, end[1] - req.goal.y_m) < 0.5, end)
            check(resp.statistics.effective_budget_ms == LONG_BUDGET_MS, resp.statistics)

            check_stream(stub, pb, req, resp)
            check_deadlines(stub, pb, grpc, req)

            # A malformed request is INVALID_ARGUMENT naming the field.
            bad = pb.PlanRequest()
            bad.CopyFrom(req)
            bad.start.values[0] = float("nan")
            try:
                stub.Plan(bad, timeout=10)
                raise AssertionError("NaN start accepted")
            except grpc.RpcError as e:
                check(e.code() == grpc.StatusCode.INVALID_ARGUMENT, e)
                check("start.x_m" in e.details(), e.details())
            print("python client: Health, ListMaps, ListModels, Predict, Plan (%s), PlanStream, "
                  "deadlines OK" % pb.Outcome.Name(resp.outcome))
        finally:
            proc.send_signal(signal.SIGTERM)
            rc = proc.wait(timeout=30)
        check(rc == 0, "server exit code %d after SIGTERM" % rc)


if __name__ == "__main__":
    main()
