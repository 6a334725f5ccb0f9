name: joint_limits_j1_negative
description: >
  Thesis 5.4.1 (Figures 5.19-5.22): joint 1 starts at -2.2 rad with the arm
  reaching behind the robot, and the goal lies a further 1.7 rad around the
  base at the same radius and height, tool pointing down. The least-norm
  motion turns joint 1 into its negative limit: without the joint term the
  run ends there (limit_violation, joint 1); with the exponential term
  (eq. 4.42) joints 2, 3 and 5 take over the turn and the goal is reached.
  The start pose and goal are ours: the thesis does not list its pairs.
robot:
  initial_q: [-2.2, 0.2, 0, -1.9, 0, 2.1, 0.785398]
world:
  ground: true
task:
  goal: {xyz: [-0.4398, 0.4155, 0.293], rpy: [3.14159265, 0, 2.3832]}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 30
pipeline:
  planner: {plugin: edt_astar}
  trajectory: {plugin: relaxed_bspline}
  guidance: {plugin: los}
  controller: {plugin: qp_soft, params: {joint_term: exponential}}
variants:
  with_joint_term: {}
  no_joint_term: {pipeline: {controller: {params: {joint_term: none}}}}
