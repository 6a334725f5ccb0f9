#!/usr/bin/python3
"""Sweeps qp_soft's mu (the weight of |qdot|^2) on the thesis 5.1.1 scenario:
prints a table and plots the time to goal and the max cross-track error
against mu (the joint-limit margin, nearly flat on this path, is in the table).

usage: ./scripts/run python scripts/examples/sweep_mu.py [--out DIR] [--quick]
"""
import argparse
import os

import numpy as np

import vsnet

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--scenario", default=os.path.join(ROOT, "assets", "scenarios", "thesis", "5_1_1_no_obstacles.yaml"))
parser.add_argument("--out", default=os.path.join(ROOT, "out", "sweep_mu"), help="where sweep_mu.png goes")
parser.add_argument("--quick", action="store_true", help="3 values instead of 9 (for tests)")
args = parser.parse_args()

mus = np.geomspace(1e-4, 1e-1, 3 if args.quick else 9)
registry = vsnet.Registry()  # load the plugins once for the whole sweep
rows = []
print(f"{'mu [s^2/rad^2]':>15} {'status':>16} {'t [s]':>7} {'cross-track max [mm]':>21} {'joint margin [rad]':>19}")
for mu in mus:
    scenario = vsnet.Scenario.load(args.scenario, set={"pipeline.controller.plugin": "qp_soft",
                                                       "pipeline.controller.params.mu": float(mu)})
    result, _ = vsnet.run(scenario, trace=False, registry=registry)
    reached = result["time_to_goal_s"] is not None
    # a case that did not reach keeps the time it ran, drawn apart below
    t = result["time_to_goal_s"] if reached else result["timing"]["sim_s"]
    rows.append((mu, t, reached, result["cross_track_error_m"]["max"], result["joint_limit_margin_min_rad"]))
    print(f"{mu:15.4g} {result['status']:>16} {t:7.3f} {1e3 * rows[-1][3]:21.2f} {rows[-1][4]:19.3f}")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("(no matplotlib: table only)")
else:
    mu, t, reached, cross, _ = (np.array(column) for column in zip(*rows))
    reached = reached.astype(bool)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.semilogx(mu, t, "-", color="tab:blue", lw=0.8)
    ax.semilogx(mu[reached], t[reached], "o", color="tab:blue", label="time to goal")
    if (~reached).any():
        ax.semilogx(mu[~reached], t[~reached], "x", color="tab:blue", ms=9, mew=2,
                    label="not reached (time it ran)")
    ax.set_xlabel("mu [s^2/rad^2]")
    ax.set_ylabel("time to goal [s]", color="tab:blue")
    ax.grid(lw=0.3)
    ax2 = ax.twinx()
    ax2.semilogx(mu, 1e3 * cross, "s--", color="tab:red", label="max cross-track")
    ax2.set_ylabel("max cross-track error [mm]", color="tab:red")
    ax.legend(handles=ax.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0], fontsize=8,
              loc="upper left")
    ax.set_title(f"qp_soft mu sweep on {os.path.basename(args.scenario)}")
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "sweep_mu.png")
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")
