#!/usr/bin/python3
"""Steps a run, drops an obstacle onto the path ahead of the robot mid-run,
replans around it, and shows that the run still succeeds.

usage: ./scripts/run python scripts/examples/step_by_step.py
"""
import os
import sys

import numpy as np

import vsnet

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
scenario = vsnet.Scenario.load(os.path.join(ROOT, "assets", "scenarios", "thesis", "5_1_1_no_obstacles.yaml"))

sim = vsnet.Simulation(scenario)
sim.plan()
print(f"planned: {len(sim.waypoints)} waypoints, curve {sim.curve.length:.3f} m")
while sim.time < 0.5 and not sim.done:
    sim.step(100)
    st = sim.state
    print(f"  t={st.t:.2f} s  s*={st.s_star:.3f} m  cross-track {1e3 * st.cross_track_m:.2f} mm"
          f"  clearance {1e3 * st.clearance.distance:.0f} mm ({st.clearance.link})")

# a ball 20 cm further along the path
old_curve = sim.curve.sample(300)
ball = sim.curve.position(sim.state.s_star + 0.20)
sim.world.add_sphere("ball", 0.03, ball)
print(f"t={sim.time:.2f} s: ball at {ball.round(3)}; replanning from the current configuration")
if not sim.replan():
    sys.exit(f"replanning failed: {sim.result()['message']}")
# the new engine's distance field sees the ball: the old curve ran through it
print(f"old curve's closest approach to an obstacle: {1e3 * sim.field.distance(old_curve).min():.0f} mm;"
      f" new curve's: {1e3 * sim.field.distance(sim.curve.sample(300)).min():.0f} mm"
      f" ({len(sim.waypoints)} waypoints, {sim.curve.length:.3f} m)")

result = sim.run_to_end()
print(f"t={sim.time:.2f} s: {result['status']}, success {result['success']},"
      f" min clearance {1e3 * result['min_clearance_m']:.1f} mm to {result['min_clearance_obstacle']}"
      f" ({result['min_clearance_link']}), contacts {len(result['contacts'])}")
print(f"segments before the replan: {[(s['status'], s['replanned_at_s']) for s in sim.segments]}")
sys.exit(0 if result["success"] else 1)
