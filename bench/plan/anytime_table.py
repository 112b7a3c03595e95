#!/usr/bin/env python3
"""Anytime cost curves from lcplan-plan-bench --json output.

Usage: anytime_table.py RUNS.jsonl [RUNS2.jsonl ...] [--iterations 25000,50000,...]
                        [--seconds 0.5,1,2] [--baseline dirt_rand] [--tag-files]

Every run line carries `cost_trace`, the [iteration, time_s, cost_s] of each improvement of its
exact solution. The cost a run had at a checkpoint is the last improvement at or before it, so one
long run gives the cost of every shorter budget: with an iteration cap (`--max-iterations`) a DIRT
run is deterministic and its first n iterations are those of a run capped at n; time checkpoints
(`--seconds`) are exact for the run itself but depend on the machine's speed and load.

Prints, per robot and planner (maps pooled), at each checkpoint: the median cost over the
problem's geometric lower bound (`lower_bound_s`, see target_table.py) over the runs solved by
then, with their count; then each planner's paired median cost ratio against the baseline planner
(same map, problem and seed, both solved by then), with the number of pairs.

--tag-files names each planner by its file as well (planner@file stem), to compare runs of the
same planners with different parameters or binaries.
"""
import argparse
import json
import os
import statistics
import sys
from collections import defaultdict


def load(paths, tag_files):
    runs = defaultdict(dict)  # (robot, planner) -> {(map, problem, seed): run}
    for path in paths:
        stem = os.path.splitext(os.path.basename(path))[0]
        with open(path) as f:
            for line in f:
                r = json.loads(line)
                if "planner" not in r:
                    continue  # the summary line
                if "cost_trace" not in r:
                    sys.exit(f"{path}: a run without cost_trace (an lcplan-plan-bench older "
                             "than the anytime curves)")
                name = f"{r['planner']}@{stem}" if tag_files else r["planner"]
                runs[(r["robot"], name)][(r["map"], r["problem"], r["seed"])] = r
    return runs


def cost_at(run, checkpoint, column):
    """The run's exact-solution cost at the checkpoint (column 0: iteration, 1: time_s)."""
    cost = None
    for sample in run["cost_trace"]:
        if sample[column] > checkpoint:
            break
        cost = sample[2]
    return cost


def fmt(value, count):
    return f"{value:6.3f} ({count:3d})" if count else f"{'-':>6} ({count:3d})"


def table(runs, robot, checkpoints, column, baseline, unit):
    names = sorted(n for (rb, n) in runs if rb == robot)
    head = "".join(f"{c:>14g}" for c in checkpoints)
    print(f"\n{robot}: median cost / lower bound (runs solved) at {unit}\n{'planner':<28}{head}")
    for name in names:
        cells = []
        for cp in checkpoints:
            v = [cost_at(r, cp, column) / r["lower_bound_s"] for r in runs[(robot, name)].values()
                 if cost_at(r, cp, column) is not None and r["lower_bound_s"] > 0]
            cells.append(fmt(statistics.median(v) if v else 0.0, len(v)))
        print(f"{name:<28}" + "".join(f"{c:>14}" for c in cells))
    base = [n for n in names if n.split("@")[0] == baseline]
    if not base:
        return
    ref = runs[(robot, base[0])]
    print(f"paired cost / {base[0]} (pairs)")
    for name in names:
        if name == base[0]:
            continue
        cells = []
        for cp in checkpoints:
            v = []
            for key, r in runs[(robot, name)].items():
                a = cost_at(r, cp, column)
                b = cost_at(ref[key], cp, column) if key in ref else None
                if a is not None and b:
                    v.append(a / b)
            cells.append(fmt(statistics.median(v) if v else 0.0, len(v)))
        print(f"{name:<28}" + "".join(f"{c:>14}" for c in cells))


def checkpoints(text, kind):
    try:
        values = [float(x) for x in text.split(",") if x]
    except ValueError:
        sys.exit(f"--{kind}: '{text}' is not a comma-separated list of numbers")
    if not values or any(v <= 0 for v in values):
        sys.exit(f"--{kind}: checkpoints must be positive")
    return sorted(values)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="lcplan-plan-bench --json output files")
    ap.add_argument("--iterations", default="25000,50000,100000,200000,400000",
                    help="iteration checkpoints, comma separated")
    ap.add_argument("--seconds", default="", help="time checkpoints, seconds, comma separated")
    ap.add_argument("--baseline", default="dirt_rand", help="planner of the paired ratios")
    ap.add_argument("--tag-files", action="store_true", help="name planners planner@file")
    a = ap.parse_args()
    runs = load(a.runs, a.tag_files)
    for robot in sorted({rb for (rb, _) in runs}):
        table(runs, robot, checkpoints(a.iterations, "iterations"), 0, a.baseline, "iterations")
        if a.seconds:
            table(runs, robot, checkpoints(a.seconds, "seconds"), 1, a.baseline, "seconds")


if __name__ == "__main__":
    main()
