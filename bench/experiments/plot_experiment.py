#!/usr/bin/python3
"""Figures of an `lcplan experiment report` directory, one set per robot.

Reads DIR/curves_ROBOT.json and DIR/paths_ROBOT.json (written by `lcplan experiment report`) and
writes DIR/ROBOT_results.{png,svg} (normalised cost vs normalised time and iterations: median
and interquartile band per planner and blossom; share of runs solved vs normalised time and
iterations) and DIR/ROBOT_paths.{png,svg} (each planner's path on the example problem).

Usage: /usr/bin/python3 plot_experiment.py --dir DIR --robot ROBOT
"""
import argparse
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"dirt_rand": "tab:gray", "dirt_lc": "tab:blue", "dirt_ma": "tab:red",
         "sst": "tab:green", "rrt": "tab:olive", "rrt_lc": "tab:purple"}
DASH = {"1": ":", "8": "-", "32": "--"}


def style(group):
    base, _, blossom = group.partition("_b")
    return STYLE.get(base, "black"), DASH.get(blossom, "-")


def values(seq):
    return [math.nan if v is None else v for v in seq]


def cost_panel(ax, grid, groups, xlabel):
    for group, c in groups.items():
        color, dash = style(group)
        ax.plot(grid, values(c["median"]), dash, color=color, label=group, drawstyle="steps-post")
        ax.fill_between(grid, values(c["q1"]), values(c["q3"]), color=color, alpha=0.12, step="post",
                        linewidth=0)
    ax.set_xscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("cost / best cost found (median, IQR)")
    ax.grid(True, which="both", alpha=0.3)


def share_panel(ax, grid, groups, xlabel):
    for group, c in groups.items():
        color, dash = style(group)
        ax.plot(grid, [100.0 * v for v in c["solved_share"]], dash, color=color, label=group,
                drawstyle="steps-post")
    ax.set_xscale("log")
    ax.set_ylim(0, 100)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("runs solved (%)")
    ax.grid(True, which="both", alpha=0.3)


def results_figure(d, robot, out):
    fig, axes = plt.subplots(1, 4, figsize=(18, 4.6))
    cost_panel(axes[0], d["time_grid"], d["vs_time"], "time / largest first-solution time")
    cost_panel(axes[1], d["iteration_grid"], d["vs_iterations"],
               "iterations / largest first-solution iterations")
    share_panel(axes[2], d["time_grid"], d["vs_time"], "time / largest first-solution time")
    share_panel(axes[3], d["iteration_grid"], d["vs_iterations"],
                "iterations / largest first-solution iterations")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="center right", fontsize=8, title="planner_b<blossom>")
    fig.suptitle(f"{robot}: cost (lower is better) and share solved (higher is better)")
    fig.tight_layout(rect=(0, 0, 0.9, 0.95))
    for ext in ("png", "svg"):
        fig.savefig(f"{out}.{ext}", dpi=80)
    plt.close(fig)


def read_map(path):
    with open(path) as f:
        lines = [l.rstrip("\r\n") for l in f]
    i = lines.index("map")
    rows = lines[i + 1:]
    height = len(rows)
    return [[0 if c in ".GS" else 1 for c in row] for row in rows], height


# The paths figure's layout: at most this many panels a row, each this wide (inches) at this
# resolution, so that a panel is about 550 px wide whatever the number of planners.
PATH_COLUMNS = 3
PATH_PANEL_IN = 5.0
PATH_DPI = 110


def paths_figure(p, robot, out, resolution_m=0.1):
    paths = p["paths"]
    if not paths or not os.path.exists(p["map_file"]):
        return False
    grid, height = read_map(p["map_file"])
    width = len(grid[0])
    n = len(paths)
    cols = min(n, PATH_COLUMNS)
    rows = (n + cols - 1) // cols
    panel_h = PATH_PANEL_IN * height / width + 0.9  # the map, its title and axis labels
    fig, axes = plt.subplots(rows, cols, figsize=(PATH_PANEL_IN * cols, panel_h * rows + 0.5),
                             squeeze=False)
    extent = (0, width * resolution_m, 0, height * resolution_m)
    for ax in axes.flat:
        ax.axis("off")
    for ax, path in zip(axes.flat, sorted(paths, key=lambda q: q["group"])):
        ax.axis("on")
        ax.imshow(grid, cmap="Greys", extent=extent, interpolation="nearest", vmin=0, vmax=1.6)
        xs = [q[0] for q in path["path_xy"]]
        ys = [q[1] for q in path["path_xy"]]
        color, _ = style(path["group"])
        if xs:
            ax.plot(xs, ys, color=color, linewidth=2.0)
        ax.plot(path["start"][0], path["start"][1], "o", color="black", markersize=6)
        ax.add_patch(plt.Circle(path["goal"], path["tolerance_m"], color="tab:orange"))
        cost = "no solution" if not path["solved"] else f"cost {path['cost_s']:.1f} s"
        ax.set_title(f"{path['group']}: {cost}", fontsize=12)
        ax.set_xlabel("x (m)", fontsize=10)
        ax.set_ylabel("y (m)", fontsize=10)
        ax.tick_params(labelsize=9)
    fig.suptitle(f"{robot} on {p['map']}, problem 0, first seed (start: black dot, goal: orange)",
                 fontsize=13)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(f"{out}.{ext}", dpi=PATH_DPI)
    plt.close(fig)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", required=True)
    ap.add_argument("--robot", required=True)
    a = ap.parse_args()
    # The robot name becomes part of file names: a plain component only (no "/", "..").
    if not re.fullmatch(r"[A-Za-z0-9._-]{1,128}", a.robot) or a.robot in (".", ".."):
        ap.error(f"--robot {a.robot!r} is not a plain file name ([A-Za-z0-9._-])")
    with open(os.path.join(a.dir, f"curves_{a.robot}.json")) as f:
        curves = json.load(f)
    results_figure(curves, a.robot, os.path.join(a.dir, f"{a.robot}_results"))
    with open(os.path.join(a.dir, f"paths_{a.robot}.json")) as f:
        paths = json.load(f)
    paths_figure(paths, a.robot, os.path.join(a.dir, f"{a.robot}_paths"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
