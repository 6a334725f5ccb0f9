#!/usr/bin/python3
"""Joint positions and joint velocities of a run, with their limits, from
trace.csv (like the thesis's Figures 5.19-5.26 and B.1-B.8).

    scripts/plot_joints.py RUN_DIR [RUN_DIR ...] [--out FILE.png] [--joints 1,3]
        [--limits assets/robots/panda_limits.yaml] [--urdf assets/robots/panda.urdf]

Each RUN_DIR holds a trace.csv (and result.json, whose status goes into the
title). One column of plots per run: positions on top, commanded velocities
below, each joint's limits dashed in its colour. Several runs side by side
compare e.g. the variants with and without the joint term.
"""
import argparse
import csv
import json
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def read_limits(urdf):
    """(lower, upper, velocity) per actuated joint, in URDF order [rad, rad/s]."""
    limits = []
    for joint in ET.parse(urdf).getroot().iter("joint"):
        if joint.get("type") not in ("revolute", "prismatic"):
            continue
        lim = joint.find("limit")
        limits.append((float(lim.get("lower")), float(lim.get("upper")), float(lim.get("velocity"))))
    return limits


def read_trace(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = [h.strip() for h in rows[0]]
    data = np.array([[float(x) for x in r] for r in rows[1:] if r], dtype=float)
    return {name: data[:, i] for i, name in enumerate(header)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", help="run folders with trace.csv")
    parser.add_argument("--out", default=None, help="image file (default RUN_DIR/joints.png)")
    parser.add_argument("--joints", default="1,2,3,4,5,6,7", help="1-based joints to draw")
    parser.add_argument("--urdf", default=os.path.join(ROOT, "assets", "robots", "panda.urdf"))
    parser.add_argument("--velocity", choices=["cmd", "measured"], default="cmd",
                        help="commanded (cmd_dq) or measured (dq) joint velocities")
    args = parser.parse_args()

    joints = [int(j) for j in args.joints.split(",")]
    limits = read_limits(args.urdf)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, axes = plt.subplots(2, len(args.runs), figsize=(6.5 * len(args.runs), 8), squeeze=False,
                             sharex="col")
    for col, run in enumerate(args.runs):
        trace = read_trace(os.path.join(run, "trace.csv"))
        title = os.path.basename(os.path.normpath(run))
        result_path = os.path.join(run, "result.json")
        if os.path.exists(result_path):
            with open(result_path) as f:
                result = json.load(f)
            title = f"{result.get('scenario', '')} / {result.get('variant', '')}: {result.get('status', '')}"
            if result.get("message"):
                title += "\n" + result["message"]
        t_ms = 1000.0 * trace["t"]
        top, bottom = axes[0][col], axes[1][col]
        for k, j in enumerate(joints):
            c = colours[k % len(colours)]
            lower, upper, vmax = limits[j - 1]
            top.plot(t_ms, trace[f"q{j}"], color=c, label=f"joint {j}")
            top.axhline(lower, color=c, linestyle="--", linewidth=0.8)
            top.axhline(upper, color=c, linestyle="--", linewidth=0.8)
            name = f"cmd_dq{j}" if args.velocity == "cmd" else f"dq{j}"
            bottom.plot(t_ms, trace[name], color=c, label=f"joint {j}")
            bottom.axhline(vmax, color=c, linestyle="--", linewidth=0.8)
            bottom.axhline(-vmax, color=c, linestyle="--", linewidth=0.8)
        top.set_title(title, fontsize=9)
        top.set_ylabel("joint position [rad]")
        bottom.set_ylabel(("commanded" if args.velocity == "cmd" else "measured") + " joint velocity [rad/s]")
        bottom.set_xlabel("time [ms]")
        top.grid(True, alpha=0.3)
        bottom.grid(True, alpha=0.3)
        top.legend(fontsize=7, loc="best")
    fig.tight_layout()
    out = args.out or os.path.join(args.runs[0], "joints.png")
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
