name: wall
description: a small box on the straight line to the goal; straight_line + dls must hit it
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  obstacles:
    - {name: wall, box: [0.06, 0.06, 0.06], pose: {xyz: [0.40, -0.15, 0.44]}}
task:
  goal: {xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}
  timeout: 10
pipeline:
  planner: {plugin: straight_line}
  trajectory: {plugin: polyline}
  guidance: {plugin: pursuit}
  controller: {plugin: dls}
