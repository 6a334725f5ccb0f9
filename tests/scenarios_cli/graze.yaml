name: graze
description: >
  Random cluttered scene 106 of seed 1 (scripts/random_clutter): the tool-only
  net grazes box3 with the wrist by under 1 mm, within Bullet's edge rounding.
robot:
  initial_q: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - {name: box0, box: [0.2210, 0.0564, 0.1888], pose: {xyz: [0.4418, 0.1837, 1.0167], rpy: [0.0000, 0.0000, -2.8582]}}
    - {name: box1, box: [0.1489, 0.1473, 0.2532], pose: {xyz: [0.2887, -0.4809, 0.6740], rpy: [0.0000, 0.0000, -1.4075]}}
    - {name: ball2, sphere: 0.1085, pose: {xyz: [0.7680, 0.3818, 0.9485], rpy: [0.0000, 0.0000, 0.0000]}}
    - {name: box3, box: [0.2575, 0.2314, 0.1169], pose: {xyz: [0.2615, 0.3370, 0.8321], rpy: [0.0000, 0.0000, -0.1844]}}
    - {name: ball4, sphere: 0.1170, pose: {xyz: [0.2058, -0.4548, 0.5023], rpy: [0.0000, 0.0000, 0.0000]}}
    - {name: box5, box: [0.2246, 0.2066, 0.0912], pose: {xyz: [0.7574, -0.3573, 0.8720], rpy: [0.0000, 0.0000, 2.0486]}}
    - {name: ball6, sphere: 0.0647, pose: {xyz: [-0.0611, -0.5927, 0.9009], rpy: [0.0000, 0.0000, 0.0000]}}
task:
  goal: {xyz: [0.3781, 0.2513, 0.3791], rpy: [3.14159265, 0, 0]}
  approach: {direction: [0, 0, -1], distance: 0.10}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 30
pipeline:
  planner: {plugin: edt_astar}
  trajectory: {plugin: relaxed_bspline}
  guidance: {plugin: los}
  controller: {plugin: dls}
