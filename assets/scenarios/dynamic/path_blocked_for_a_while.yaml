name: path_blocked_for_a_while
description: >
  The default task while a box (12 cm, held by someone out of view) is
  put onto the arm's path ahead of the tool at t = 0.6-1.0 s, stays there
  until 3.5 s and is taken away by 4.0 s. Base: the arm meets it; variant
  ssm: the arm stops short of it (every moving obstacle is treated as a
  person's body part) and completes the task once the way is clear.
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - {name: side_box, box: [0.2, 0.2, 0.3], pose: {xyz: [0.45, 0.35, 0.15]}}
    - name: carried_box
      box: [0.12, 0.12, 0.12]
      pose: {xyz: [0.46, -0.75, 0.42]}
      motion:
        keyframes:
          - {t: 0.6, xyz: [0.46, -0.75, 0.42]}
          - {t: 1.0, xyz: [0.47, -0.24, 0.42]}
          - {t: 3.5, xyz: [0.47, -0.24, 0.42]}
          - {t: 4.0, xyz: [0.46, -0.75, 0.42]}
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
