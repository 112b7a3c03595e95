#!/usr/bin/python3
"""A small lcplan client in Python: the any-language example.

Lists the maps and models, asks the learned controller for one control (Predict) and plans one
trajectory (Plan) with its states sampled in time (PlanRequest.sample_period_s: the poses a
tracking controller follows) around one moving obstacle (PlanRequest.obstacles: a person walking
at a constant velocity from t = 0, the start state's time), printing one JSON object per answer. It draws nothing. It uses the same gRPC
service config as the C++ client (deploy/service-config.json: round_robin over every address of
the target, retries of UNAVAILABLE and RESOURCE_EXHAUSTED with backoff), so it spreads over
replicas and retries on another one the same way.

Needs Debian's python3-grpcio and python3-grpc-tools (or pip's grpcio, grpcio-tools). The stubs are
generated from proto/ into a temporary directory at start (see generate_stubs).

  examples/python/lcplan_client.py --target 127.0.0.1:50051
  examples/python/lcplan_client.py --target dns:///lcplan-headless.planning.svc.cluster.local:50051 \\
      --tls-ca ca.pem
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def generate_stubs(proto_dir, out_dir):
    """Message classes from the system protoc, the service stub from grpc_tools.

    Debian 12's python3-grpc-tools bundles a protoc that predates proto3 `optional`, so the
    service stub (which only names the message classes) is generated from a copy without the
    `optional` labels; the messages come from the system protoc and keep field presence. With a
    recent grpcio-tools, `python3 -m grpc_tools.protoc --python_out --grpc_python_out` alone works.
    """
    from grpc_tools import protoc
    proto = os.path.join(proto_dir, "lcplan", "v1", "planner.proto")
    stripped = os.path.join(out_dir, "stripped", "lcplan", "v1")
    os.makedirs(stripped)
    with open(proto) as f:
        text = re.sub(r"^(\s*)optional\s+", r"\1", f.read(), flags=re.M)
    with open(os.path.join(stripped, "planner.proto"), "w") as f:
        f.write(text)
    gen = os.path.join(out_dir, "gen")
    os.makedirs(gen)
    if protoc.main(["grpc_tools.protoc", "-I" + os.path.join(out_dir, "stripped"),
                    "--grpc_python_out=" + gen, os.path.join(stripped, "planner.proto")]) != 0:
        sys.exit("grpc_tools.protoc failed on %s" % proto)
    subprocess.run(["protoc", "-I" + proto_dir, "--python_out=" + gen, proto], check=True)
    sys.path.insert(0, gen)


def channel(args):
    import grpc
    with open(args.service_config) as f:
        service_config = f.read()
    json.loads(service_config)  # a clear error here rather than a silent default in gRPC
    options = [("grpc.service_config", service_config), ("grpc.enable_retries", 1),
               ("grpc.keepalive_time_ms", 60000)]
    if args.tls_ca:
        def read(path):
            with open(path, "rb") as f:
                return f.read()
        creds = grpc.ssl_channel_credentials(
            root_certificates=read(args.tls_ca),
            private_key=read(args.tls_key) if args.tls_key else None,
            certificate_chain=read(args.tls_cert) if args.tls_cert else None)
        return grpc.secure_channel(args.target, creds, options=options)
    return grpc.insecure_channel(args.target, options=options)


def values(text):
    return [float(v) for v in text.split(",")]


# A comma-separated list of numbers whose first one is negative ("-2,2.5,0").
NEGATIVE_LIST = re.compile(r"-[0-9.][0-9.eE+-]*(,[-+]?[0-9.][0-9.eE+-]*)*")


def join_negative_values(argv):
    """`--start -2,2.5,0` as `--start=-2,2.5,0`: argparse takes an argument that starts with '-'
    for an option, unless it is one negative number, so a list starting with a negative number
    would be refused ("expected one argument")."""
    out = []
    i = 0
    while i < len(argv):
        if (argv[i].startswith("--") and "=" not in argv[i] and i + 1 < len(argv)
                and NEGATIVE_LIST.fullmatch(argv[i + 1])):
            out.append(argv[i] + "=" + argv[i + 1])
            i += 2
        else:
            out.append(argv[i])
            i += 1
    return out


def outcome_name(pb, outcome):
    """exact_solution for OUTCOME_EXACT_SOLUTION: the spelling of the C++ client and the server's
    log (the wire keeps the enum)."""
    name = pb.Outcome.Name(outcome)
    return (name[len("OUTCOME_"):] if name.startswith("OUTCOME_") else name).lower()


def person_gap_m(person, samples):
    """Smallest distance between the person's disc and the robot's centre at the sample times
    (the person at time t is at its given place moved by velocity * t), metres; None without
    samples. The server keeps it above the robot's radius plus the safety margin at every
    instant; at the samples, this shows it."""
    gaps = [((s.state.values[0] - person.disc.x_m - person.velocity.vx_mps * s.time_s) ** 2 +
             (s.state.values[1] - person.disc.y_m - person.velocity.vy_mps * s.time_s) ** 2) ** 0.5
            - person.disc.radius_m for s in samples]
    return min(gaps) if gaps else None


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--target", default="127.0.0.1:50051",
                    help="gRPC target: host:port, dns:///name:port, ipv4:a:p,b:p")
    ap.add_argument("--service-config", default=os.path.join(ROOT, "deploy", "service-config.json"))
    ap.add_argument("--proto-dir", default=os.path.join(ROOT, "proto"))
    ap.add_argument("--tls-ca", help="TLS: PEM CA of the server's certificate")
    ap.add_argument("--tls-cert", help="mutual TLS: PEM client certificate")
    ap.add_argument("--tls-key", help="mutual TLS: PEM client key")
    ap.add_argument("--map", default="Berlin_1_512")
    ap.add_argument("--model", default="second_order")
    ap.add_argument("--planner", default="dirt_ma")
    ap.add_argument("--start", default="28.35,48.65,-1.75,0,0",
                    help="x,y,theta[,v_l,v_r] (a leading negative number is fine: -2,2.5,0)")
    ap.add_argument("--goal", default="21.45,11.15", help="x,y")
    ap.add_argument("--budget-ms", type=float, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--person", type=values, default=values("36,51.2,-1.0,0"),
                    help="the moving obstacle: x,y (m) at t = 0 and its velocity vx,vy (m/s)")
    ap.add_argument("--max-iterations", type=int, default=0,
                    help="end the search after this many iterations (0: only the budget ends it)")
    ap.add_argument("--sample-period-s", type=float, default=1.0,
                    help="answer the states every this many seconds (0: off)")
    return ap.parse_args(join_negative_values(argv))


def main():
    args = parse_args(sys.argv[1:])

    with tempfile.TemporaryDirectory() as tmp:
        generate_stubs(args.proto_dir, tmp)
        from lcplan.v1 import planner_pb2 as pb
        from lcplan.v1 import planner_pb2_grpc as pb_grpc

        stub = pb_grpc.PlannerStub(channel(args))
        maps = stub.ListMaps(pb.ListMapsRequest(), timeout=10).maps
        print(json.dumps({"maps": [m.name for m in maps]}))
        models = stub.ListModels(pb.ListModelsRequest(), timeout=10).models
        print(json.dumps({"models": [m.name for m in models]}))

        start = values(args.start)
        waypoint = [start[0] + 1.0, start[1] + 0.5] + start[2:]
        query = pb.PredictQuery(state=pb.State(values=start), waypoint=pb.State(values=waypoint))
        p = stub.Predict(pb.PredictRequest(model=args.model, queries=[query]),
                         timeout=10).predictions[0]
        print(json.dumps({"predict": {"control": list(p.control.values),
                                      "duration_s": p.duration_s,
                                      "position_error_m": p.position_error_m}}))

        goal = values(args.goal)
        person = pb.Obstacle(id="walker", disc=pb.Disc(x_m=args.person[0], y_m=args.person[1],
                                                       radius_m=0.3),
                             velocity=pb.Velocity(vx_mps=args.person[2], vy_mps=args.person[3]))
        request = pb.PlanRequest(map=args.map, model=args.model, planner=args.planner,
                                 start=pb.State(values=start),
                                 goal=pb.Goal(x_m=goal[0], y_m=goal[1], tolerance_m=0.5),
                                 budget_ms=args.budget_ms, seed=args.seed,
                                 max_iterations=args.max_iterations,
                                 sample_period_s=args.sample_period_s,
                                 obstacles=[person], safety_margin_m=0.1)
        r = stub.Plan(request, timeout=args.budget_ms / 1000.0 + 10)
        print(json.dumps({"plan": {"outcome": outcome_name(pb, r.outcome),
                                   "cost_s": r.statistics.cost_s,
                                   "states": len(r.trajectory.states),
                                   "iterations": r.statistics.iterations,
                                   "obstacles": len(request.obstacles),
                                   "person_gap_m": person_gap_m(person, r.trajectory.samples)}}))
        # One line per sample: time since the start (s), then the state in the model's layout.
        names = next(m.state_names for m in models if m.name == args.model)
        print(json.dumps({"samples": {"columns": ["time_s"] + list(names),
                                      "rows": [[s.time_s] + list(s.state.values)
                                               for s in r.trajectory.samples]}}))


if __name__ == "__main__":
    main()
