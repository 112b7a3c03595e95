#!/usr/bin/python3
"""SIGHUP reloads lcplan-server's artifacts without a restart.

Starts lcplan-server (127.0.0.1, port 0 read back from its log) with one model and one map, then:
1. copies a second bundle into --maps, sends SIGHUP, waits for the reload's log line, and plans
   on the new map (an exact solution);
2. replaces the model with a corrupt file, sends SIGHUP: the reload logs the file as skipped,
   ListModels still lists the model, Predict and Plan still answer with it;
the process keeps running throughout, and SIGTERM still exits 0. Every SIGHUP goes to the process
id the server wrote to --pid-file (which must be its own), and the file is gone after it exits.
Every wait is bounded.
(Health during reloads: server_reload_test.)
"""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from python_client_test import generate_stubs  # noqa: E402

ADDED_SOURCE = "Boston_0_256"
ADDED = "added_city"


def check(ok, what):
    """Fails the test with `what` unless `ok`: an explicit check that python3 -O keeps."""
    if not ok:
        raise AssertionError(what)


class Server:
    """lcplan-server as a child process; its log lines are collected by a thread."""

    def __init__(self, binary, mdir, bdir, pid_file):
        self.pid_file = pid_file
        self.proc = subprocess.Popen(
            [binary, "--listen", "127.0.0.1:0", "--models", mdir, "--maps", bdir,
             "--max-inflight", "2", "--no-request-log", "--pid-file", pid_file],
            stderr=subprocess.PIPE, text=True)
        self.lines = []
        self.lock = threading.Lock()
        threading.Thread(target=self._drain, daemon=True).start()
        m = self.wait_line(r"listening on port (\d+)", 0, 60)
        self.port = int(m.group(1))
        self.wait_line(r"SERVING", 0, 60)

    def _drain(self):
        for line in self.proc.stderr:
            with self.lock:
                self.lines.append(line)

    def count(self):
        with self.lock:
            return len(self.lines)

    def wait_line(self, pattern, start, timeout_s):
        """The first match of `pattern` in log lines from index `start` on, within timeout_s."""
        deadline = time.time() + timeout_s
        while time.time() < deadline:
            with self.lock:
                for line in self.lines[start:]:
                    m = re.search(pattern, line)
                    if m:
                        return m
            if self.proc.poll() is not None:
                break
            time.sleep(0.02)
        with self.lock:
            log = "".join(self.lines)
        raise AssertionError("no log line /%s/ within %d s:\n%s" % (pattern, timeout_s, log))

    def sighup_and_wait(self):
        mark = self.count()
        with open(self.pid_file) as f:
            pid = int(f.read().strip())
        check(pid == self.proc.pid, "--pid-file holds %d, the server is %d" % (pid, self.proc.pid))
        os.kill(pid, signal.SIGHUP)
        self.wait_line(r"reload: \d+ models, \d+ maps", mark, 60)
        with self.lock:
            return "".join(self.lines[mark:])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", required=True)
    ap.add_argument("--proto-dir", required=True)
    ap.add_argument("--models", required=True)
    ap.add_argument("--maps", required=True)
    ap.add_argument("--model", default="second_order")
    ap.add_argument("--map", default="Berlin_0_256")
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        generate_stubs(args.proto_dir, tmp)
        import grpc
        from lcplan.v1 import planner_pb2 as pb
        from lcplan.v1 import planner_pb2_grpc as pb_grpc

        mdir, bdir = os.path.join(tmp, "models"), os.path.join(tmp, "maps")
        os.makedirs(mdir)
        os.makedirs(bdir)
        model_file = os.path.join(mdir, args.model + ".lcm")
        shutil.copyfile(os.path.join(args.models, args.model + ".lcm"), model_file)
        shutil.copyfile(os.path.join(args.maps, args.map + ".lcmap"),
                        os.path.join(bdir, args.map + ".lcmap"))
        pid_file = os.path.join(tmp, "server.pid")
        server = Server(args.server, mdir, bdir, pid_file)
        try:
            channel = grpc.insecure_channel("127.0.0.1:%d" % server.port)
            stub = pb_grpc.PlannerStub(channel)
            models = stub.ListModels(pb.ListModelsRequest(), timeout=10).models
            dim = len(models[0].state_names)

            def names():
                return sorted(m.name for m in stub.ListMaps(pb.ListMapsRequest(), timeout=10).maps)

            def plan_somewhere(map_name):
                """An exact solution between free points 3 m apart (each search ended by an
                iteration cap, so the same on any machine)."""
                info = [m for m in stub.ListMaps(pb.ListMapsRequest(), timeout=10).maps
                        if m.name == map_name][0]
                for k in range(60):
                    sx = info.width_m * (0.1 + 0.8 * ((k * 7) % 40) / 40.0)
                    sy = info.height_m * (0.1 + 0.8 * ((k * 13) % 40) / 40.0)
                    req = pb.PlanRequest(
                        map=map_name, model=args.model, planner="dirt_ma",
                        start=pb.State(values=[sx, sy, 0.0] + [0.0] * (dim - 3)),
                        goal=pb.Goal(x_m=sx + 3.0, y_m=sy, tolerance_m=0.5),
                        budget_ms=60000, max_iterations=3000, seed=3,
                        stop_at_first_solution=True)
                    resp = stub.Plan(req, timeout=30)
                    if resp.outcome == pb.OUTCOME_EXACT_SOLUTION:
                        return resp
                raise AssertionError("no exact solution on %s in 60 tries" % map_name)

            check(names() == [args.map], names())
            try:
                stub.Plan(pb.PlanRequest(map=ADDED, model=args.model, planner="dirt_ma",
                                         start=pb.State(values=[1.0, 1.0, 0.0] + [0.0] * (dim - 3)),
                                         goal=pb.Goal(x_m=2.0, y_m=1.0, tolerance_m=0.5),
                                         budget_ms=100), timeout=10)
                raise AssertionError("a map that is not there yet was planned on")
            except grpc.RpcError as e:
                check(e.code() == grpc.StatusCode.NOT_FOUND, e)

            # 1. A new bundle, then SIGHUP.
            shutil.copyfile(os.path.join(args.maps, ADDED_SOURCE + ".lcmap"),
                            os.path.join(bdir, ADDED + ".lcmap"))
            log = server.sighup_and_wait()
            check("1 loaded" in log, log)
            check(names() == sorted([args.map, ADDED]), names())
            resp = plan_somewhere(ADDED)
            check(len(resp.trajectory.states) >= 2, resp.trajectory)

            # 2. The model replaced by a corrupt file (atomically, as a deploy would), SIGHUP.
            with open(model_file + ".tmp", "wb") as f:
                f.write(b"LCPLAN but truncated")
            os.replace(model_file + ".tmp", model_file)
            log = server.sighup_and_wait()
            check("skipped" in log and (args.model + ".lcm") in log, log)
            listed = [m.name for m in stub.ListModels(pb.ListModelsRequest(), timeout=10).models]
            check(listed == [args.model], listed)
            state = [5.0, 5.0, 0.0] + [0.0] * (dim - 3)
            q = pb.PredictQuery(state=pb.State(values=state),
                                waypoint=pb.State(values=[6.0, 5.0, 0.0] + [0.0] * (dim - 3)))
            predicted = stub.Predict(pb.PredictRequest(model=args.model, queries=[q]), timeout=10)
            check(len(predicted.predictions) == 1, predicted)
            plan_somewhere(args.map)
            check(server.proc.poll() is None, "the server exited")
            print("SIGHUP: added map planned on; corrupt model skipped, old one serving")
        finally:
            server.proc.send_signal(signal.SIGTERM)
            rc = server.proc.wait(timeout=30)
        check(rc == 0, "server exit code %d after SIGTERM" % rc)
        check(not os.path.exists(pid_file), "--pid-file is left behind after the exit")


if __name__ == "__main__":
    main()
