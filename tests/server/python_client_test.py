#!/usr/bin/python3
"""Any-language check of lcplan-server: a Python gRPC client calls ListMaps, Predict and Plan
(and lists the services through server reflection).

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
import signal
import subprocess
import sys
import tempfile
import threading
import time


GRPC_PROTO_DIR = "/usr/share/grpc-proto"


def check_reflection(channel):
    import reflection_v1alpha_pb2 as reflection_pb2
    import reflection_v1alpha_pb2_grpc as reflection_pb2_grpc
    stub = reflection_pb2_grpc.ServerReflectionStub(channel)
    request = reflection_pb2.ServerReflectionRequest(list_services="")
    names = set()
    for response in stub.ServerReflectionInfo(iter([request]), timeout=10):
        names.update(s.name for s in response.list_services_response.service)
    assert "lcplan.v1.Planner" in names and "grpc.health.v1.Health" in names, names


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
    assert rc == 0, "grpc_tools.protoc failed"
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
    assert rc == 0, "grpc_tools.protoc failed on reflection.proto"
    sys.path.insert(0, gen)


def start_server(binary, models, maps, model, map_name, tmp):
    mdir = os.path.join(tmp, "models")
    bdir = os.path.join(tmp, "maps")
    os.makedirs(mdir)
    os.makedirs(bdir)
    for src, dst in ((os.path.join(models, model + ".lcm"), mdir),
                     (os.path.join(maps, map_name + ".lcmap"), bdir)):
        if not os.path.exists(src):
            sys.exit("missing test artifact %s (make models / make build)" % src)
        os.symlink(os.path.abspath(src), os.path.join(dst, os.path.basename(src)))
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

            maps = stub.ListMaps(pb.ListMapsRequest(), timeout=10).maps
            assert [m.name for m in maps] == [args.map], maps
            info = maps[0]
            assert info.width_cells > 0 and info.resolution_m > 0 and info.radius_m > 0
            assert abs(info.width_m - info.width_cells * info.resolution_m) < 1e-9

            models = stub.ListModels(pb.ListModelsRequest(), timeout=10).models
            assert [m.name for m in models] == [args.model], models
            dim = len(models[0].state_names)
            assert dim in (3, 5)

            # Predict: a waypoint 1 m ahead; the reached state must be finite and the reported
            # error consistent with it.
            state = [info.width_m / 2, info.height_m / 2, 0.0] + [0.0] * (dim - 3)
            waypoint = [state[0] + 1.0, state[1], 0.0] + [0.0] * (dim - 3)
            q = pb.PredictQuery(state=pb.State(values=state), waypoint=pb.State(values=waypoint))
            preds = stub.Predict(pb.PredictRequest(model=args.model, queries=[q, q]),
                                 timeout=10).predictions
            assert len(preds) == 2
            p = preds[0]
            assert len(p.control.values) == 2 and len(p.reached.values) == dim
            assert models[0].t_min_s - 1e-9 <= p.duration_s <= models[0].t_max_s + 1e-9
            err = math.hypot(p.reached.values[0] - waypoint[0], p.reached.values[1] - waypoint[1])
            assert abs(err - p.position_error_m) < 1e-6, (err, p.position_error_m)

            # Plan: look for a start and a goal 3 m apart that are free (a start or goal in
            # collision is an outcome, OK), bounded to 40 tries, then plan for real.
            def request(sx, sy, budget_ms, planner="dirt_rand"):
                return pb.PlanRequest(
                    map=args.map, model=args.model, planner=planner,
                    start=pb.State(values=[sx, sy, 0.0] + [0.0] * (dim - 3)),
                    goal=pb.Goal(x_m=sx + 3.0, y_m=sy, tolerance_m=0.5),
                    budget_ms=budget_ms, seed=3, stop_at_first_solution=True)
            invalid = (pb.OUTCOME_START_INVALID, pb.OUTCOME_GOAL_INVALID)
            req = None
            for k in range(40):
                sx = info.width_m * (0.1 + 0.8 * ((k * 7) % 40) / 40.0)
                sy = info.height_m * (0.1 + 0.8 * ((k * 13) % 40) / 40.0)
                probe = stub.Plan(request(sx, sy, 50), timeout=30)
                if probe.outcome not in invalid:
                    req = request(sx, sy, 500, "dirt_ma")
                    break
            assert req is not None, "no free start/goal pair found"
            resp = stub.Plan(req, timeout=30)
            assert resp.seed == 3
            assert resp.outcome == pb.OUTCOME_EXACT_SOLUTION, resp
            t = resp.trajectory
            assert len(t.states) == len(t.controls) + 1 == len(t.durations_s) + 1
            assert abs(sum(t.durations_s) - resp.statistics.cost_s) < 1e-6
            end = t.states[-1].values
            assert math.hypot(end[0] - req.goal.x_m, end[1] - req.goal.y_m) < 0.5
            assert 0 < resp.statistics.effective_budget_ms <= 500

            # A malformed request is INVALID_ARGUMENT naming the field.
            bad = pb.PlanRequest()
            bad.CopyFrom(req)
            bad.start.values[0] = float("nan")
            try:
                stub.Plan(bad, timeout=10)
                raise AssertionError("NaN start accepted")
            except grpc.RpcError as e:
                assert e.code() == grpc.StatusCode.INVALID_ARGUMENT, e
                assert "start.x_m" in e.details(), e.details()
            print("python client: ListMaps, ListModels, Predict, Plan (%s) OK" %
                  pb.Outcome.Name(resp.outcome))
        finally:
            proc.send_signal(signal.SIGTERM)
            rc = proc.wait(timeout=30)
        assert rc == 0, "server exit code %d after SIGTERM" % rc


if __name__ == "__main__":
    main()
