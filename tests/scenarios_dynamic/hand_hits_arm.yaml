name: hand_hits_arm
description: >
  A hand (capsule) reaches to where the arm's hand is at t = 1.2 s and
  parks there: without speed scaling and without whole-arm dampers the
  moving arm runs into it; with speed scaling (variant ssm) the arm has
  stopped when the hand arrives, so the contact is a person touching a
  stopped robot. For the contact's robot field and for `vsnet check` with
  moving obstacles. Variant dampers: qp_soft's whole-arm dampers with the
  hand's perceived velocity (NEO's form): the arm gives way and finishes
  without contact.
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - name: hand
      capsule: {radius: 0.04, length: 0.12}
      pose: {xyz: [0.95, -0.15, 0.45], rpy: [0, 1.5708, 0]}
      motion:
        keyframes:
          - {t: 0.5, xyz: [0.95, -0.15, 0.45]}
          - {t: 1.2, xyz: [0.48, -0.15, 0.45]}
          - {t: 3.2, xyz: [0.48, -0.15, 0.45]}
          - {t: 4.0, xyz: [0.95, -0.15, 0.45]}
task:
  goal: {xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}
  approach: {direction: [0, 0, -1], distance: 0.10}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 20
sim:
  stop_on_contact: false
variants:
  ssm: {ssm: {speed_scaling: true}}
  dampers:
    pipeline:
      controller: {plugin: qp_soft, params: {collision_avoidance: velocity_damper}}
# the thesis pipeline, named: these scenes were designed and measured with it
# (the tool-space plan and the whole-arm dampers as the reactive layer)
pipeline:
  planner: {plugin: edt_astar}
  trajectory: {plugin: relaxed_bspline}
  guidance: {plugin: los}
  controller: {plugin: qp_soft, params: {collision_avoidance: none}}
