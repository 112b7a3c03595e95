#!/usr/bin/env python3
"""The planner target table from lcplan-plan-bench --json output.

Usage: target_table.py RUNS.jsonl [RUNS2.jsonl ...] [--markdown OUT.md]

Reads the per-run JSON lines (summary lines are skipped), groups them by robot and planner (all
maps together) and prints, per robot, a table of: runs solved, median cost (s), median cost over
the problem's geometric lower bound, median time and iterations to the first solution (over
solved runs), iterations per second; then checks the targets. Costs of different problems
are compared through cost / lower bound, so that maps and problems pool; "x beats y" compares
those medians (cost), or the medians of first-solution time / iterations.

The geometric lower bound (lower_bound_s) is max(0, 0.973 * L - goal tolerance) / 0.7 m/s, with L
the 16-connected grid shortest path of the disc centre through the free space
(map::FreeSpace::ShortestPathLengthM; 0.973 corrects its at most 2.7 % excess over the continuous
shortest path).
"""
import argparse
import json
import statistics
import sys
from collections import defaultdict

PLANNERS = ["dirt_ma", "dirt_lc", "dirt_rand", "rrt_lc", "sst", "rrt"]


def median(values):
    return statistics.median(values) if values else float("nan")


def summarise(runs):
    solved = [r for r in runs if r["solved"]]
    elapsed = sum(r["elapsed_s"] for r in runs)
    return {
        "runs": len(runs),
        "solved": len(solved),
        "invalid": sum(1 for r in solved if not r["valid"]),
        "cost_s": median([r["cost_s"] for r in solved]),
        "cost_lb": median([r["cost_over_lower_bound"] for r in solved
                           if r["cost_over_lower_bound"] is not None]),
        "first_s": median([r["first_solution_s"] for r in solved
                           if r["first_solution_s"] is not None]),
        "first_it": median([r["first_solution_iteration"] for r in solved
                            if r["first_solution_iteration"] is not None]),
        "it_per_s": sum(r["iterations"] for r in runs) / elapsed if elapsed > 0 else 0.0,
    }


def check(targets, name, ok, detail):
    targets.append((name, ok, detail))


def paired_ratio(runs, a, b, key):
    """Median over (map, problem, seed) solved by both of a's key / b's key."""
    index = {(r["map"], r["problem"], r["seed"]): r for r in runs.get(b, []) if r["solved"]}
    ratios = []
    for r in runs.get(a, []):
        o = index.get((r["map"], r["problem"], r["seed"]))
        if r["solved"] and o is not None and r[key] is not None and o[key]:
            ratios.append(r[key] / o[key])
    return median(ratios), len(ratios)


def targets_for(s):
    t = []
    if "dirt_ma" not in s:
        return t
    ma = s["dirt_ma"]
    check(t, "dirt_ma solves >= 95 %", ma["solved"] >= 0.95 * ma["runs"],
          f'{ma["solved"]}/{ma["runs"]}')
    check(t, "dirt_ma median cost <= 1.5 x lower bound", ma["cost_lb"] <= 1.5,
          f'{ma["cost_lb"]:.3f} x')
    if "sst" in s:
        sst = s["sst"]
        check(t, "dirt_ma median cost <= 0.4 x sst's", ma["cost_lb"] <= 0.4 * sst["cost_lb"],
              f'{ma["cost_lb"]:.3f} vs 0.4 x {sst["cost_lb"]:.3f} = {0.4 * sst["cost_lb"]:.3f}')
        check(t, "dirt_ma median first-solution time <= 0.2 x sst's",
              ma["first_s"] <= 0.2 * sst["first_s"],
              f'{ma["first_s"]:.3f} s vs 0.2 x {sst["first_s"]:.3f} s')
    if "dirt_rand" in s:
        rnd = s["dirt_rand"]
        check(t, "dirt_ma median cost <= 0.75 x dirt_rand's", ma["cost_lb"] <= 0.75 * rnd["cost_lb"],
              f'{ma["cost_lb"]:.3f} vs 0.75 x {rnd["cost_lb"]:.3f}')
    if "dirt_lc" in s and "dirt_rand" in s:
        lc, rnd = s["dirt_lc"], s["dirt_rand"]
        check(t, "dirt_lc beats dirt_rand on cost", lc["cost_lb"] < rnd["cost_lb"],
              f'{lc["cost_lb"]:.3f} vs {rnd["cost_lb"]:.3f}')
        check(t, "dirt_lc beats dirt_rand on iterations to first solution",
              lc["first_it"] < rnd["first_it"], f'{lc["first_it"]:.0f} vs {rnd["first_it"]:.0f}')
    if "dirt_lc" in s:
        lc = s["dirt_lc"]
        check(t, "dirt_ma beats dirt_lc on cost", ma["cost_lb"] < lc["cost_lb"],
              f'{ma["cost_lb"]:.3f} vs {lc["cost_lb"]:.3f}')
        check(t, "dirt_ma beats dirt_lc on time to first solution", ma["first_s"] < lc["first_s"],
              f'{ma["first_s"]:.3f} vs {lc["first_s"]:.3f} s')
        check(t, "dirt_ma beats dirt_lc on iterations to first solution",
              ma["first_it"] < lc["first_it"], f'{ma["first_it"]:.0f} vs {lc["first_it"]:.0f}')
    return t


def learned_vs_random_targets(runs, s, robot):
    """The learned-controls claims as paired medians (same map, problem and seed, both solved)."""
    t = []
    if not all(p in s for p in ("dirt_ma", "dirt_lc", "dirt_rand")):
        return t
    ma, lc, rnd = s["dirt_ma"], s["dirt_lc"], s["dirt_rand"]

    def paired(a, b, key):
        return paired_ratio(runs, a, b, key)

    if robot == "second_order":
        r, n = paired("dirt_lc", "dirt_rand", "cost_s")
        check(t, "paired dirt_lc / dirt_rand cost <= 0.85", r <= 0.85, f"{r:.3f}, {n} pairs")
        r, n = paired("dirt_lc", "dirt_rand", "first_solution_iteration")
        check(t, "dirt_lc needs fewer iterations to its first solution (paired)", r < 1.0,
              f"{r:.3f}, {n} pairs")
        r, n = paired("dirt_ma", "dirt_rand", "cost_s")
        check(t, "paired dirt_ma / dirt_rand cost <= 0.80", r <= 0.80, f"{r:.3f}, {n} pairs")
        for key in ("cost_s", "first_solution_s", "first_solution_iteration"):
            r, n = paired("dirt_ma", "dirt_lc", key)
            check(t, f"dirt_ma <= dirt_lc on {key} (paired)", r <= 1.0, f"{r:.3f}, {n} pairs")
        check(t, "dirt_ma median cost <= 1.25 x lower bound", ma["cost_lb"] <= 1.25,
              f'{ma["cost_lb"]:.3f} x')
    else:
        r, n = paired("dirt_ma", "dirt_rand", "cost_s")
        check(t, "paired dirt_ma / dirt_rand cost <= 0.5", r <= 0.5, f"{r:.3f}, {n} pairs")
        check(t, "dirt_ma median cost <= 1.15 x lower bound", ma["cost_lb"] <= 1.15,
              f'{ma["cost_lb"]:.3f} x')
    check(t, "dirt_ma solves at least as many as dirt_lc and dirt_rand",
          ma["solved"] >= lc["solved"] and ma["solved"] >= rnd["solved"],
          f'{ma["solved"]} vs {lc["solved"]}, {rnd["solved"]}')
    return t


def best_known_over(runs, planner):
    """Median over `planner`'s solved runs of (best cost any run found for that problem) / its cost:
    how close any planner could get relative to `planner` on these problems and budgets."""
    best = {}
    for rs in runs.values():
        for r in rs:
            if r["solved"]:
                k = (r["map"], r["problem"])
                best[k] = min(best.get(k, float("inf")), r["cost_s"])
    ratios = [best[(r["map"], r["problem"])] / r["cost_s"] for r in runs.get(planner, [])
              if r["solved"]]
    return median(ratios), len(ratios)


NARROW_M = 0.4  # plan::kNarrowBottleneckM


def narrow_open_table(runs):
    """Solved share and median cost / LB split by the problem's bottleneck clearance."""
    out = ["| planner | narrow solved | narrow cost / LB | open solved | open cost / LB |",
           "|---|---|---|---|---|"]
    for p in PLANNERS + sorted(set(runs) - set(PLANNERS)):
        if p not in runs:
            continue
        cells = []
        for narrow in (True, False):
            rs = [r for r in runs[p] if r.get("bottleneck_clearance_m") is not None and
                  (r["bottleneck_clearance_m"] < NARROW_M) == narrow]
            solved = [r for r in rs if r["solved"]]
            cells.append(f"{len(solved)}/{len(rs)}")
            cells.append(f'{median([r["cost_over_lower_bound"] for r in solved]):.3f}')
        out.append(f"| {p} | " + " | ".join(cells) + " |")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="lcplan-plan-bench --json output files")
    ap.add_argument("--markdown", help="also write the tables to this file")
    args = ap.parse_args()
    by_robot = defaultdict(lambda: defaultdict(list))
    meta = defaultdict(set)
    for path in args.runs:
        with open(path) as f:
            for line in f:
                line = line.strip()
                if not line.startswith("{") or '"summary"' in line[:12]:
                    continue
                r = json.loads(line)
                if "planner" not in r:
                    continue
                by_robot[r["robot"]][r["planner"]].append(r)
                meta[r["robot"]].add((r["map"], r["problem"], r["seed"], r["budget_ms"], r["blossom"]))
    out = []
    for robot in sorted(by_robot):
        keys = meta[robot]
        maps = sorted({k[0] for k in keys})
        out.append(f"### {robot}: {', '.join(maps)}; {len({(k[0], k[1]) for k in keys})} problems, "
                   f"{len({k[2] for k in keys})} seeds, budget {sorted({k[3] for k in keys})} ms, "
                   f"blossom {sorted({k[4] for k in keys})}\n")
        out.append("| planner | solved | median cost (s) | median cost / LB | median first sol. (s) "
                   "| median first sol. (it) | it/s |")
        out.append("|---|---|---|---|---|---|---|")
        s = {}
        for p in PLANNERS + sorted(set(by_robot[robot]) - set(PLANNERS)):
            if p not in by_robot[robot]:
                continue
            s[p] = summarise(by_robot[robot][p])
            x = s[p]
            inv = f' ({x["invalid"]} invalid!)' if x["invalid"] else ""
            out.append(f'| {p} | {x["solved"]}/{x["runs"]}{inv} | {x["cost_s"]:.1f} | '
                       f'{x["cost_lb"]:.3f} | {x["first_s"]:.3f} | {x["first_it"]:.0f} | '
                       f'{x["it_per_s"]:.0f} |')
        out.append("")
        for name, ok, detail in targets_for(s):
            out.append(f'- {"PASS" if ok else "MISS"}: {name} ({detail})')
        learned = learned_vs_random_targets(by_robot[robot], s, robot)
        if learned:
            out.append("")
            out.append("Learned vs random controls (paired):")
            for name, ok, detail in learned:
                out.append(f'- {"PASS" if ok else "MISS"}: {name} ({detail})')
        out.append("")
        out.append(f"Narrow (bottleneck clearance < {NARROW_M} m) and open problems:")
        out.append("")
        out.extend(narrow_open_table(by_robot[robot]))
        out.append("")
        best, n_best = best_known_over(by_robot[robot], "dirt_rand")
        out.append(f"Best cost any run found for the problem / dirt_rand's cost: median {best:.3f} "
                   f"({n_best} dirt_rand runs)")
        out.append("")
        out.append("Paired medians (same map, problem and seed, both solved):")
        for a, b in [("dirt_ma", "dirt_lc"), ("dirt_ma", "dirt_rand"), ("dirt_lc", "dirt_rand"),
                     ("dirt_ma", "sst"), ("dirt_ma", "rrt")]:
            if a not in s or b not in s:
                continue
            parts = []
            for key in ("cost_s", "first_solution_s", "first_solution_iteration"):
                ratio, n = paired_ratio(by_robot[robot], a, b, key)
                parts.append(f"{key} {ratio:.3f}")
            out.append(f"- {a} / {b} ({n} pairs): " + ", ".join(parts))
        out.append("")
    text = "\n".join(out)
    print(text)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
