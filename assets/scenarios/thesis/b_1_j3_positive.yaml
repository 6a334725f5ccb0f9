name: joint_limits_j3_positive
description: >
  Thesis appendix B.1 (Figures B.1-B.4): joint 3 starts at 2.3 rad with joint
  2 near 0, so joints 1 and 3 turn about nearly the same axis, and the goal
  is the start pose turned 1.5 rad about the base's z axis. The least-norm
  motion shares the turn between joints 1 and 3 and drives joint 3 into its
  positive limit: without the joint term the run ends there
  (limit_violation, joint 3); with the exponential term (eq. 4.42) joint 1
  takes over the turn and the goal is reached. The start pose and goal are
  ours: the thesis does not list its pairs.
robot:
  initial_q: [0.3, 0.1, 2.3, -1.9, 0, 2.1, 0.785398]
world:
  ground: true
task:
  goal: {xyz: [-0.3475, -0.4816, 0.4537], rpy: [-3.06436, -0.26599, -2.20104]}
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
