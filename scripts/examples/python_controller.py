#!/usr/bin/python3
"""A damped-least-squares controller written in Python, run in place of the C++
`dls` plugin and compared with it: same law, same limit shaping, so the two
runs should agree to rounding, and the Python one costs more per tick.

usage: ./scripts/run python scripts/examples/python_controller.py [SCENARIO.yaml]
"""
import os
import sys

import numpy as np

import vsnet

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def braking_speed(d, a, j, dt):
    """Largest speed towards a limit d away that can still stop at deceleration a, reached at jerk j."""
    lag = dt + a / j
    v = np.minimum(d / dt, a * (np.sqrt(lag * lag + 2.0 * np.maximum(d, 0.0) / a) - lag))
    return np.where(d <= 0.0, 0.0, v)


def ramp_speed(v, prev, j, dt):
    """Highest next command from which the acceleration can return to zero before passing v."""
    k = 1.0 / (2.0 * j * dt * dt)
    y = (np.sqrt(1.0 + 4.0 * k * np.maximum(v - prev, 0.0)) - 1.0) / (2.0 * k)
    return np.where(prev >= v, v, np.minimum(v, prev + y))


def smooth_interval(lim, prev, prevprev, dt, fraction):
    """Acceleration and jerk bounds on the next command; the jerk bound alone where they conflict."""
    a = fraction * lim.acceleration * dt
    j = fraction * lim.jerk * dt * dt
    centre = 2.0 * prev - prevprev
    lo, hi = np.maximum(prev - a, centre - j), np.minimum(prev + a, centre + j)
    conflict = lo > hi
    return np.where(conflict, centre - j, lo), np.where(conflict, centre + j, hi)


class PythonDls(vsnet.Controller):
    """dq = J^T (J J^T + lambda^2 I)^-1 [v_ref; w_ref], shaped to the limits as plugins/controller/dls does."""

    name = "dls"

    def __init__(self, lam=0.05, margin=0.95, position_margin=0.005):
        self.lam, self.margin, self.position_margin = lam, margin, position_margin

    def update(self, state, reference):
        J, dt, lim, m = state.J, state.dt, state.limits, self.margin
        q, prev, prevprev = state.q, state.dq_cmd_prev, state.dq_cmd_prevprev
        twist = np.concatenate((reference.v_ref, reference.w_ref))
        dq = J.T @ np.linalg.solve(J @ J.T + self.lam ** 2 * np.eye(6), twist)
        # velocity: scale the whole vector, so the tool keeps its direction
        v = m * lim.velocity
        dq *= min(1.0, np.min(v / np.maximum(np.abs(dq), 1e-300)))
        # acceleration: scale the change, so a start from rest ramps every joint together
        change = dq - prev
        a = m * lim.acceleration * dt
        dq = prev + min(1.0, np.min(a / np.maximum(np.abs(change), 1e-300))) * change
        # per joint: the jerk bound and the safety box (velocity, position with braking distance)
        aa, jj = m * lim.acceleration, m * lim.jerk
        up = braking_speed(lim.upper - self.position_margin - q, aa, jj, dt)
        down = braking_speed(q - (lim.lower + self.position_margin), aa, jj, dt)
        safe_lo = -np.minimum(ramp_speed(v, -prev, jj, dt), down)
        safe_hi = np.minimum(ramp_speed(v, prev, jj, dt), up)
        lo, hi = smooth_interval(lim, prev, prevprev, dt, m)
        box_lo, box_hi = np.maximum(lo, safe_lo), np.minimum(hi, safe_hi)
        empty = box_lo > box_hi
        if empty.any():  # the margin is the reserve: retry at the full limits
            lo1, hi1 = smooth_interval(lim, prev, prevprev, dt, 1.0)
            lo2, hi2 = np.maximum(lo1, safe_lo), np.minimum(hi1, safe_hi)
            still = lo2 > hi2
            nearest = np.where(hi1 < safe_lo, hi1, lo1)
            box_lo = np.where(empty, np.where(still, nearest, lo2), box_lo)
            box_hi = np.where(empty, np.where(still, nearest, hi2), box_hi)
        return np.clip(dq, box_lo, box_hi)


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
