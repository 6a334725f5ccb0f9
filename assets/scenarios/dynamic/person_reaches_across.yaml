# written by scripts/person_scenario.py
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
    - {name: table, box: [0.7, 1.2, 0.1], pose: {xyz: [0.75, 0, 0.05]}}
    - {name: torso, capsule: {radius: 0.16, length: 0.45}, pose: {xyz: [1.2, 0, 0.9]}}
    - {name: head, sphere: 0.1, pose: {xyz: [1.2, 0, 1.42]}}
    - name: upper_arm
      capsule: {radius: 0.055, length: 0.19}
      pose: {xyz: [0.9791, 0.12, 0.8116], rpy: [0, 3.2916, 0]}
      motion:
        keyframes:
          - {t: 0.6, xyz: [0.9791, 0.12, 0.8116], rpy: [0, 3.2916, 0]}
          - {t: 1.6, xyz: [0.8695, 0.12, 0.8993], rpy: [0, 4.3416, 0]}
          - {t: 3.4, xyz: [0.8695, 0.12, 0.8993], rpy: [0, 4.3416, 0]}
          - {t: 4.6, xyz: [0.9791, 0.12, 0.8116], rpy: [0, 3.2916, 0]}
    - name: forearm
      capsule: {radius: 0.045, length: 0.19}
      pose: {xyz: [0.9387, 0.12, 0.5446], rpy: [0, 3.2916, 0]}
      motion:
        keyframes:
          - {t: 0.6, xyz: [0.9387, 0.12, 0.5446], rpy: [0, 3.2916, 0]}
          - {t: 1.6, xyz: [0.6179, 0.12, 0.8014], rpy: [0, 4.3416, 0]}
          - {t: 3.4, xyz: [0.6179, 0.12, 0.8014], rpy: [0, 4.3416, 0]}
          - {t: 4.6, xyz: [0.9387, 0.12, 0.5446], rpy: [0, 3.2916, 0]}
    - name: hand
      capsule: {radius: 0.045, length: 0.05}
      pose: {xyz: [0.9103, 0.12, 0.3567], rpy: [0, 3.2916, 0]}
      motion:
        keyframes:
          - {t: 0.6, xyz: [0.9103, 0.12, 0.3567], rpy: [0, 3.2916, 0]}
          - {t: 1.6, xyz: [0.4408, 0.12, 0.7326], rpy: [0, 4.3416, 0]}
          - {t: 3.4, xyz: [0.4408, 0.12, 0.7326], rpy: [0, 4.3416, 0]}
          - {t: 4.6, xyz: [0.9103, 0.12, 0.3567], rpy: [0, 3.2916, 0]}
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
