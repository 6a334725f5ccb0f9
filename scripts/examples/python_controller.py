#!/usr/bin/python3
"""A damped-least-squares controller written in Python, run in place of the C++
`dls` plugin and compared with it: same law, same limit shaping, so the two
runs should agree to rounding, and the Python one costs more per tick. The
limit shaping is the engine's own (vsnet.shape_command).

usage: ./scripts/run python scripts/examples/python_controller.py [SCENARIO.yaml]
"""
import os
import sys

import numpy as np

import vsnet

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


class PythonDls(vsnet.Controller):
    """dq = J^T (J J^T + lambda^2 I)^-1 [v_ref; w_ref], shaped to the limits as plugins/controller/dls does."""

    name = "dls"

    def __init__(self, lam=0.05, margin=0.95, position_margin=0.005):
        self.lam, self.margin, self.position_margin = lam, margin, position_margin

    def update(self, state, reference):
        J = state.J
        twist = np.concatenate((reference.v_ref, reference.w_ref))
        dq = J.T @ np.linalg.solve(J @ J.T + self.lam ** 2 * np.eye(6), twist)
        # the engine's limit shaping, as the C++ dls applies it: velocity and
        # acceleration scaled as whole vectors (the tool keeps its direction),
        # then each joint clamped to its jerk, velocity and braking-distance box
        return vsnet.shape_command(dq, state, margin=self.margin, position_margin=self.position_margin)


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "assets", "scenarios", "default.yaml")
    scenario = vsnet.Scenario.load(path, set={"pipeline.controller.plugin": "dls"})
    cpp, cpp_trace = vsnet.run(scenario)
    py, py_trace = vsnet.run(scenario, controller=PythonDls())
    print(f"{'':28} {'C++ dls':>14} {'Python dls':>14}")
    for label, get in [
        ("controller", lambda r: r["plugins"]["controller"]["name"]),
        ("status", lambda r: r["status"]),
        ("time to goal [s]", lambda r: r["time_to_goal_s"]),
        ("cross-track max [mm]", lambda r: round(1e3 * r["cross_track_error_m"]["max"], 3)),
        ("final position error [mm]", lambda r: round(1e3 * r["final_position_error_m"], 4)),
        ("limit violations", lambda r: sum(r["limit_violations"].values())),
        ("controller median [us]", lambda r: r["timing"]["controller_us"]["median"]),
        ("controller p99 [us]", lambda r: r["timing"]["controller_us"]["p99"]),
        ("tick median [us]", lambda r: r["timing"]["step_us"]["median"]),
    ]:
        print(f"{label:28} {str(get(cpp)):>14} {str(get(py)):>14}")
    n = min(cpp_trace.ticks, py_trace.ticks)
    dq_diff = np.abs(cpp_trace.cmd_dq[:n] - py_trace.cmd_dq[:n]).max()
    q_diff = np.abs(cpp_trace.q[:n] - py_trace.q[:n]).max()
    print(f"largest difference over {n} ticks: command {dq_diff:.2e} rad/s, joints {q_diff:.2e} rad")
    return 0 if py["success"] and cpp["status"] == py["status"] else 1


if __name__ == "__main__":
    sys.exit(main())
