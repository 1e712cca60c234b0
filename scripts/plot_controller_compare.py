#!/usr/bin/env python3
"""Turns controller_compare's --csv output into PNGs like the paper's Fig. 3 (x-y trajectories of DFL alone and
the switching controller) and Fig. 4 (heading against time).

Usage: plot_controller_compare.py TRAJECTORIES.csv [--out-dir DIR]
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402

# DFL alone is drawn on top (dashed): the two coincide until the switching controller's heading stage.
STYLE = {"dfl": ("DFL alone", "tab:orange", "--", 3), "switching": ("switching controller", "tab:blue", "-", 2)}


def load(path):
    runs = {}
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = {"controller", "time_s", "x", "y", "theta"} - set(reader.fieldnames or [])
        if missing:
            sys.exit("%s: missing columns %s" % (path, ", ".join(sorted(missing))))
        for row in reader:
            run = runs.setdefault(row["controller"], {"t": [], "x": [], "y": [], "theta": []})
            run["t"].append(float(row["time_s"]))
            run["x"].append(float(row["x"]))
            run["y"].append(float(row["y"]))
            run["theta"].append(float(row["theta"]))
    if not runs:
        sys.exit("%s: no trajectory rows" % path)
    return runs


def finish(fig, ax, xlabel, ylabel, title, path):
    """Labels, grid, legend; saves the figure and returns its path."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv")
    parser.add_argument("--out-dir", default=".")
    parser.add_argument("--target-theta", type=float, default=None, help="draw the target heading (rad)")
    args = parser.parse_args()
    runs = load(args.csv)
    os.makedirs(args.out_dir, exist_ok=True)

    fig, ax = plt.subplots(figsize=(5, 6))
    for name, run in runs.items():
        label, color, style, z = STYLE.get(name, (name, None, "-", 2))
        ax.plot(run["x"], run["y"], style, color=color, label=label, zorder=z)
        ax.plot(run["x"][-1], run["y"][-1], "o", color=color, zorder=z)
        # An arrow for the final heading: this is where the two controllers differ (paper Fig. 3).
        theta = run["theta"][-1]
        tip = (run["x"][-1] + 0.6 * math.cos(theta), run["y"][-1] + 0.6 * math.sin(theta))
        ax.plot(*tip, alpha=0.0)  # annotations do not widen the axes; an invisible point does
        ax.annotate("", xy=tip,
                    xytext=(run["x"][-1], run["y"][-1]), zorder=z + 2,
                    arrowprops=dict(arrowstyle="-|>", color=color, linewidth=2))
    first = next(iter(runs.values()))
    ax.plot(first["x"][0], first["y"][0], "ks", label="start")
    ax.set_aspect("equal", adjustable="datalim")
    xy_path = finish(fig, ax, "x [m]", "y [m]", "Trajectories (cf. paper Fig. 3)",
                     os.path.join(args.out_dir, "controller_compare_xy.png"))

    fig, ax = plt.subplots(figsize=(7, 3.5))
    for name, run in runs.items():
        label, color, style, z = STYLE.get(name, (name, None, "-", 2))
        ax.plot(run["t"], run["theta"], style, color=color, label=label, zorder=z)
    if args.target_theta is not None:
        ax.axhline(args.target_theta, color="k", linewidth=0.8, label="target heading")
    heading_path = finish(fig, ax, "time [s]", "heading theta [rad]", "Heading (cf. paper Fig. 4)",
                          os.path.join(args.out_dir, "controller_compare_heading.png"))
    print(xy_path)
    print(heading_path)


if __name__ == "__main__":
    main()
