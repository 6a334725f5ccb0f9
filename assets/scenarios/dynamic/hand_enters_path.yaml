name: hand_enters_path
description: >
  The default task (ready pose to a goal 40 cm away, tool down) while a hand
  (a capsule along x, 4 cm radius) reaches into the arm's path from the
  front at t = 0.5 s, holds there for two seconds and withdraws. Without
  speed scaling the arm runs into it; with it (variant ssm) the arm slows as
  the hand approaches, stops short of it and resumes once it has left.
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - name: hand
      capsule: {radius: 0.04, length: 0.12}
      pose: {xyz: [0.95, -0.25, 0.42], rpy: [0, 1.5708, 0]}
      motion:
        keyframes:
          - {t: 0.5, xyz: [0.95, -0.25, 0.42]}
          - {t: 1.2, xyz: [0.58, -0.25, 0.42]}
          - {t: 3.2, xyz: [0.58, -0.25, 0.42]}
          - {t: 4.0, xyz: [0.95, -0.25, 0.42]}
task:
  goal: {xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}
  approach: {direction: [0, 0, -1], distance: 0.10}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 20
sim:
  stop_on_contact: false
variants:
  ssm: {ssm: {speed_scaling: true}}
# the thesis pipeline, named: these scenes were designed and measured with it
# (the tool-space plan and the whole-arm dampers as the reactive layer)
pipeline:
  planner: {plugin: edt_astar}
  trajectory: {plugin: relaxed_bspline}
  guidance: {plugin: los}
  controller: {plugin: qp_soft}
