#!/usr/bin/python3
"""Writes assets/scenarios/dynamic/person_reaches_across.yaml: a person across
the table (torso, head, and a right arm of upper arm, forearm and hand) who
reaches over the table while the arm works. The arm is straight and hinged
at the shoulder; each part's keyframes follow its angle phi from hanging
down (0) towards the robot (pi/2 = horizontal).

  /usr/bin/python3 scripts/person_scenario.py [OUT.yaml]
"""
import math
import os
import sys

SHOULDER = (1.0, 0.12, 0.95)                      # [m] world
PARTS = [("upper_arm", 0.055, 0.0, 0.28),          # name, radius [m], from, to [m] along the arm
         ("forearm", 0.045, 0.28, 0.54),
         ("hand", 0.045, 0.54, 0.66)]
KEYS = [(0.6, 0.15), (1.6, 1.2), (3.4, 1.2), (4.6, 0.15)]  # (t [s], phi [rad])


def part_pose(phi, start, end):
    # the arm's direction; a capsule's local z turned onto it by pitch pi + phi
    d = (-math.sin(phi), 0.0, -math.cos(phi))
    mid = 0.5 * (start + end)
    return [SHOULDER[i] + d[i] * mid for i in range(3)], [0.0, math.pi + phi, 0.0]


def num(x):
    return f"{x:.4f}".rstrip("0").rstrip(".")


def vec(v):
    return "[" + ", ".join(num(x) for x in v) + "]"


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(__file__), "..", "assets", "scenarios", "dynamic", "person_reaches_across.yaml")
    parts = []
    for name, radius, start, end in PARTS:
        xyz0, rpy0 = part_pose(KEYS[0][1], start, end)
        lines = [f"    - name: {name}",
                 f"      capsule: {{radius: {radius}, length: {num(end - start - 2 * radius + 0.02)}}}",
                 f"      pose: {{xyz: {vec(xyz0)}, rpy: {vec(rpy0)}}}",
                 "      motion:", "        keyframes:"]
        for t, phi in KEYS:
            xyz, rpy = part_pose(phi, start, end)
            lines.append(f"          - {{t: {t}, xyz: {vec(xyz)}, rpy: {vec(rpy)}}}")
        parts.append("\n".join(lines))
    text = f"""# written by scripts/person_scenario.py
name: person_reaches_across
description: >
  A person stands across the table from the arm (torso, head and a right arm
  of upper arm, forearm and hand, as capsules and a sphere) and reaches over
  the table towards the arm's work area from t = 0.6 s to 1.6 s, holds the
  reach until 3.4 s and withdraws by 4.6 s, while the arm moves from its
  ready pose to a goal above the table. Base: the arm carries on (SSM
  reports the violations); variant ssm: speed and separation monitoring
  slows and stops the arm while the person is near, and it resumes.
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - {{name: table, box: [0.7, 1.2, 0.1], pose: {{xyz: [0.75, 0, 0.05]}}}}
    - {{name: torso, capsule: {{radius: 0.16, length: 0.45}}, pose: {{xyz: [1.2, 0, 0.9]}}}}
    - {{name: head, sphere: 0.1, pose: {{xyz: [1.2, 0, 1.42]}}}}
{chr(10).join(parts)}
task:
  goal: {{xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}}
  approach: {{direction: [0, 0, -1], distance: 0.10}}
  tolerance: {{position: 0.001, orientation: 0.02}}
  timeout: 20
sim:
  stop_on_contact: false
variants:
  ssm: {{ssm: {{speed_scaling: true}}}}
"""
    with open(out, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
