#!/usr/bin/env python3
"""Summarises drive_bench.sh's runs (one `lcplan drive --json` object a line, one file per
prediction and switch margin) into one JSON line: per robot and in all."""
import json
import os
import statistics
import sys


def load(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def median(xs):
    return statistics.median(xs) if xs else None


def part(runs):
    arrived = [r for r in runs if r["arrived"]]
    ratios = [r["time_ratio"] for r in arrived if r["time_ratio"] is not None]
    replans = sum(r["replans"] for r in runs)
    ws = {}
    for r in runs:
        for k, v in r["warm_start_outcomes"].items():
            ws[k] = ws.get(k, 0) + v
    return {
        "scenarios": len(runs),
        "arrival_share": len(arrived) / len(runs) if runs else None,
        "collisions": sum(r["collisions"] for r in runs),
        "runs_with_collision": sum(1 for r in runs if r["collisions"] > 0),
        "median_time_ratio": median(ratios),
        "replans": replans,
        "replans_within_deadline_share":
            sum(r["replans_within_deadline"] for r in runs) / replans if replans else None,
        "replans_failed": sum(r["replans_failed"] for r in runs),
        "plan_switches": sum(r["plan_switches"] for r in runs),
        "plan_switches_per_run": sum(r["plan_switches"] for r in runs) / len(runs) if runs else None,
        "latency_p50_ms_median": median([r["replan_latency_ms"]["p50"] for r in runs]),
        "latency_p99_ms_max": max([r["replan_latency_ms"]["p99"] for r in runs], default=None),
        "first_solution_at_iteration_0": sum(r["first_solution_at_iteration_0"] for r in runs),
        "warm_start_outcomes": ws,
    }


def main():
    out = {}
    for name in sorted(os.listdir(sys.argv[1])):
        runs = load(os.path.join(sys.argv[1], name))
        key = name[: -len(".jsonl")]
        out[key] = {"all": part(runs)}
        for model in sorted({r["model"] for r in runs}):
            out[key][model] = part([r for r in runs if r["model"] == model])
    print(json.dumps(out, sort_keys=True))


if __name__ == "__main__":
    main()
