#!/usr/bin/python3
"""Runs a scenario from Python, as `vsnet run` does, and prints what it measured.

usage: ./scripts/run python scripts/examples/run_scenario.py [SCENARIO.yaml] [--variant V] [--set KEY=VALUE]...
"""
import argparse
import os

import vsnet

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("scenario", nargs="?", default=os.path.join(ROOT, "assets", "scenarios", "default.yaml"))
parser.add_argument("--variant")
parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
parser.add_argument("--out", help="also write result.json, trace.csv, effective_scenario.yaml here")
args = parser.parse_args()

scenario = vsnet.Scenario.load(args.scenario, variant=args.variant, set=args.set)
result, trace = vsnet.run(scenario, out=args.out)

print(f"{result['scenario']} [{result['variant']}]: {result['status']}"
      f"{' (success)' if result['success'] else ''} {result['message']}")
plugins = ", ".join(f"{stage}={p['name']}" for stage, p in result["plugins"].items())
print(f"  plugins        {plugins}")
print(f"  time to goal   {result['time_to_goal_s']} s, {trace.ticks} ticks")
print(f"  position error {1e3 * result['final_position_error_m']:.3f} mm")
print(f"  cross-track    max {1e3 * result['cross_track_error_m']['max']:.2f} mm,"
      f" rms {1e3 * result['cross_track_error_m']['rms']:.2f} mm")
print(f"  min clearance  {1e3 * result['min_clearance_m']:.1f} mm"
      f" ({result['min_clearance_link']} / {result['min_clearance_obstacle']})")
print(f"  joint margin   {result['joint_limit_margin_min_rad']:.3f} rad")
# the trace is NumPy: no loops needed
speed = (trace.tool_position[1:] - trace.tool_position[:-1]) / (trace.t[1:] - trace.t[:-1])[:, None]
print(f"  tool speed     max {abs(speed).max(axis=0).round(3)} m/s per axis,"
      f" |dq| max {abs(trace.dq).max():.3f} rad/s")
