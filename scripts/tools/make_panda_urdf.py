#!/usr/bin/python3
"""Writes assets/robots/panda.urdf from the numbers in shared/panda-facts.md.

Kept so the URDF can be regenerated and reviewed as data rather than XML:
kinematics (franka_description joint origins), FCI limits, Gaz et al. 2019
inertials, Franka's coarse collision capsules (base radii) written as a
cylinder plus two end spheres, which the engine fuses back into a capsule.
"""
import math
import sys

PI = math.pi
JOINTS = [  # name, parent, child, xyz, rpy, lower, upper, velocity, effort
    ("panda_joint1", "panda_link0", "panda_link1", (0, 0, 0.333), (0, 0, 0), -2.8973, 2.8973, 2.1750, 87),
    ("panda_joint2", "panda_link1", "panda_link2", (0, 0, 0), (-PI / 2, 0, 0), -1.7628, 1.7628, 2.1750, 87),
    ("panda_joint3", "panda_link2", "panda_link3", (0, -0.316, 0), (PI / 2, 0, 0), -2.8973, 2.8973, 2.1750, 87),
    ("panda_joint4", "panda_link3", "panda_link4", (0.0825, 0, 0), (PI / 2, 0, 0), -3.0718, -0.0698, 2.1750, 87),
    ("panda_joint5", "panda_link4", "panda_link5", (-0.0825, 0.384, 0), (-PI / 2, 0, 0), -2.8973, 2.8973, 2.6100, 12),
    ("panda_joint6", "panda_link5", "panda_link6", (0, 0, 0), (PI / 2, 0, 0), -0.0175, 3.7525, 2.6100, 12),
    ("panda_joint7", "panda_link6", "panda_link7", (0.088, 0, 0), (PI / 2, 0, 0), -2.8973, 2.8973, 2.6100, 12),
]
FIXED = [  # name, parent, child, xyz, rpy
    ("panda_joint8", "panda_link7", "panda_link8", (0, 0, 0.107), (0, 0, 0)),
    ("panda_hand_joint", "panda_link8", "panda_hand", (0, 0, 0), (0, 0, -PI / 4)),
    ("panda_hand_tcp_joint", "panda_hand", "panda_hand_tcp", (0, 0, 0.1034), (0, 0, 0)),
    # fingers modelled fixed, open at 0.04 m each, on the hand's +-y axis
    ("panda_finger_joint1", "panda_hand", "panda_leftfinger", (0, 0.04, 0.0584), (0, 0, 0)),
    ("panda_finger_joint2", "panda_hand", "panda_rightfinger", (0, -0.04, 0.0584), (0, 0, PI)),
]
INERTIALS = {  # mass, com, ixx, iyy, izz, ixy, ixz, iyz
    "panda_link0": (0.629769, (-0.041018, -0.00014, 0.049974), 0.00315, 0.00388, 0.004285, 8.2904e-7, 0.00015, 8.2299e-6),
    "panda_link1": (4.970684, (3.875e-3, 2.081e-3, -0.04762), 7.0337e-1, 7.0661e-1, 9.1170e-3, -1.3900e-4, 6.7720e-3, 1.9169e-2),
    "panda_link2": (0.646926, (-3.141e-3, -2.872e-2, 3.495e-3), 7.9620e-3, 2.8110e-2, 2.5995e-2, -3.9250e-3, 1.0254e-2, 7.0400e-4),
    "panda_link3": (3.228604, (2.7518e-2, 3.9252e-2, -6.6502e-2), 3.7242e-2, 3.6155e-2, 1.0830e-2, -4.7610e-3, -1.1396e-2, -1.2805e-2),
    "panda_link4": (3.587895, (-5.317e-2, 1.04419e-1, 2.7454e-2), 2.5853e-2, 1.9552e-2, 2.8323e-2, 7.7960e-3, -1.3320e-3, 8.6410e-3),
    "panda_link5": (1.225946, (-1.1953e-2, 4.1065e-2, -3.8437e-2), 3.5549e-2, 2.9474e-2, 8.6270e-3, -2.1170e-3, -4.0370e-3, 2.2900e-4),
    "panda_link6": (1.666555, (6.0149e-2, -1.4117e-2, -1.0517e-2), 1.9640e-3, 4.3540e-3, 5.4330e-3, 1.0900e-4, -1.1580e-3, 3.4100e-4),
    "panda_link7": (0.735522, (1.0517e-2, -4.252e-3, 6.1597e-2), 1.2516e-2, 1.0027e-2, 4.8150e-3, -4.2800e-4, -1.1960e-3, -7.4100e-4),
    "panda_hand": (0.73, (-0.01, 0, 0.03), 0.001, 0.0025, 0.0017, 0, 0, 0),
    "panda_leftfinger": (0.015, (0, 0, 0), 2.375e-6, 2.375e-6, 7.5e-7, 0, 0, 0),
    "panda_rightfinger": (0.015, (0, 0, 0), 2.375e-6, 2.375e-6, 7.5e-7, 0, 0, 0),
}
AXIS_RPY = {"x": (0, PI / 2, 0), "y": (PI / 2, 0, 0), "z": (0, 0, 0), "xy": (0, PI / 2, PI / 4)}
AXIS_DIR = {"x": (1, 0, 0), "y": (0, -1, 0), "z": (0, 0, 1), "xy": (math.sqrt(0.5), math.sqrt(0.5), 0)}
CAPSULES = {  # link: [(centre, axis, length, radius)]
    "panda_link0": [((-0.075, 0, 0.06), "x", 0.03, 0.06)],
    "panda_link1": [((0, 0, -0.1915), "z", 0.283, 0.06)],
    "panda_link2": [((0, 0, 0), "z", 0.12, 0.06)],
    "panda_link3": [((0, 0, -0.145), "z", 0.15, 0.06)],
    "panda_link4": [((0, 0, 0), "z", 0.12, 0.06)],
    "panda_link5": [((0, 0, -0.26), "z", 0.10, 0.06), ((0, 0.08, -0.13), "z", 0.14, 0.025)],
    "panda_link6": [((0, 0, -0.03), "z", 0.08, 0.05)],
    "panda_link7": [((0, 0, 0.01), "z", 0.14, 0.04), ((0.04243, 0.04243, 0.082), "xy", 0.01, 0.03)],
    "panda_hand": [((0, 0, 0.04), "y", 0.10, 0.04), ((0, 0, 0.10), "y", 0.10, 0.02)],
}
COLOURS = {"panda_hand": "panda_dark", "panda_link7": "panda_dark", "panda_link0": "panda_white"}


def f(v):
    return " ".join(("%.15g" % x) if isinstance(x, float) else str(x) for x in v)


def origin(xyz, rpy):
    return f'<origin xyz="{f(xyz)}" rpy="{f(rpy)}"/>'


def capsule_elements(tag, centre, axis, length, radius, colour):
    d = AXIS_DIR[axis]
    ends = [tuple(c + s * 0.5 * length * a for c, a in zip(centre, d)) for s in (1, -1)]
    mat = f'<material name="{colour}"/>' if tag == "visual" else ""
    out = [f'    <{tag}>{origin(centre, AXIS_RPY[axis])}<geometry><cylinder radius="{radius}" length="{length}"/></geometry>{mat}</{tag}>']
    for e in ends:
        out.append(f'    <{tag}>{origin(e, (0, 0, 0))}<geometry><sphere radius="{radius}"/></geometry>{mat}</{tag}>')
    return out


def main(path):
    links = ["panda_link0"] + [j[2] for j in JOINTS] + [j[2] for j in FIXED]
    lines = ['<?xml version="1.0"?>',
             '<!-- Franka Emika Panda, written for vsnet from shared/panda-facts.md by scripts/tools/make_panda_urdf.py.',
             '     Collision and visual geometry: Franka\'s coarse capsules (base radii), each a cylinder with two end spheres. -->',
             '<robot name="panda">',
             '  <material name="panda_white"><color rgba="0.92 0.92 0.92 1"/></material>',
             '  <material name="panda_dark"><color rgba="0.25 0.25 0.28 1"/></material>']
    for link in links:
        lines.append(f'  <link name="{link}">')
        if link in INERTIALS:
            m, com, ixx, iyy, izz, ixy, ixz, iyz = INERTIALS[link]
            lines.append(f'    <inertial>{origin(com, (0, 0, 0))}<mass value="{m}"/>'
                         f'<inertia ixx="{ixx}" ixy="{ixy}" ixz="{ixz}" iyy="{iyy}" iyz="{iyz}" izz="{izz}"/></inertial>')
        for cap in CAPSULES.get(link, []):
            colour = COLOURS.get(link, "panda_white")
            lines += capsule_elements("visual", *cap, colour)
            lines += capsule_elements("collision", *cap, colour)
        lines.append('  </link>')
    for name, parent, child, xyz, rpy, lo, hi, vel, eff in JOINTS:
        lines.append(f'  <joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>'
                     f'{origin(xyz, rpy)}<axis xyz="0 0 1"/><limit lower="{lo}" upper="{hi}" velocity="{vel}" effort="{eff}"/></joint>')
    for name, parent, child, xyz, rpy in FIXED:
        lines.append(f'  <joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/>{origin(xyz, rpy)}</joint>')
    lines.append('</robot>')
    with open(path, "w") as out:
        out.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "assets/robots/panda.urdf")
