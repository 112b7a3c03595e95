#!/usr/bin/python3
"""bench/experiments/plot_experiment.py on a tiny synthetic report directory: both figures are
written, and the paths figure is readable: every panel at least MIN_PANEL_PX wide and the whole
picture at least that tall, for 2 planners (one row) and for 5 (two rows).

Usage: plot_experiment_test.py SOURCE_DIR
"""
import json
import os
import struct
import subprocess
import sys
import tempfile

MIN_PANEL_PX = 400


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path} is not a PNG")
    return struct.unpack(">II", head[16:24])


def write_report(d, groups):
    rows = ["@" * 64] + ["@" + "." * 62 + "@" for _ in range(30)] + ["@" * 64]
    map_file = os.path.join(d, "Tiny.map")
    with open(map_file, "w") as f:
        f.write("type octile\nheight 32\nwidth 64\nmap\n" + "\n".join(rows) + "\n")
    grid = [0.5, 1.0, 2.0]
    curve = {"median": [2.0, 1.5, 1.0], "q1": [1.8, 1.2, 1.0], "q3": [2.5, 1.8, 1.1],
             "solved_share": [0.2, 0.6, 1.0]}
    with open(os.path.join(d, "curves_tiny_robot.json"), "w") as f:
        json.dump({"time_grid": grid, "iteration_grid": grid,
                   "vs_time": {g: curve for g in groups}, "vs_iterations": {g: curve for g in groups}},
                  f)
    paths = [{"group": g, "path_xy": [[0.5, 0.5], [3.0, 2.0], [5.5, 2.5]], "start": [0.5, 0.5],
              "goal": [5.5, 2.5], "tolerance_m": 0.5, "solved": True, "cost_s": 12.3}
             for g in groups]
    with open(os.path.join(d, "paths_tiny_robot.json"), "w") as f:
        json.dump({"map": "Tiny", "map_file": map_file, "paths": paths}, f)


def main():
    script = os.path.join(sys.argv[1], "bench", "experiments", "plot_experiment.py")
    for groups in (["dirt_ma_b8", "dirt_rand_b8"],
                   ["dirt_lc_b8", "dirt_ma_b1", "dirt_ma_b8", "dirt_rand_b8", "sst"]):
        with tempfile.TemporaryDirectory() as d:
            write_report(d, groups)
            subprocess.run([sys.executable, script, "--dir", d, "--robot", "tiny_robot"], check=True)
            for name in ("tiny_robot_results.png", "tiny_robot_results.svg",
                         "tiny_robot_paths.png", "tiny_robot_paths.svg"):
                if not os.path.getsize(os.path.join(d, name)):
                    sys.exit(f"{name} is empty")
            width, height = png_size(os.path.join(d, "tiny_robot_paths.png"))
            columns = min(len(groups), 3)
            print(f"{len(groups)} planners: paths figure {width} x {height} px")
            if width / columns < MIN_PANEL_PX or height < MIN_PANEL_PX:
                sys.exit(f"{len(groups)} planners: the paths figure is {width} x {height} px, "
                         f"under {MIN_PANEL_PX} px a panel ({columns} a row): unreadable")
    print("plot_experiment_test: passed")


if __name__ == "__main__":
    main()
