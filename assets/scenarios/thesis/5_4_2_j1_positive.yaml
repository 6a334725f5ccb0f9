name: thesis_5_4_2_j1_positive
description: >
  Thesis 5.4.2 (Figures 5.23-5.26): joint 1 starts at +2.2 rad with the arm
  reaching behind the robot, and the goal lies a further 1.7 rad around the
  base at the same radius and height, tool pointing down. The least-norm
  motion turns joint 1 into its positive limit: without the joint term the
  run ends there (limit_violation, joint 1); with the exponential term
  (eq. 4.42) joints 2, 3 and 5 take over the turn and the goal is reached.
  In the full chapter 5 cell with the 5.4 parameters (v_max 0.3, kappa 1).
  The start pose and goal are ours: the thesis does not list its pairs. This
  pair mirrors 5.4.1; the thesis variants are 5.4.2's own experiment (below).

  Thesis's and vsnet's: the task, the chapter 5 parameters and the pipeline (A*, relaxed
  B-spline, LOS, soft QP) are the thesis's; the cell's geometry, start and goal are
  vsnet's (the thesis's figures are missing). The base case is vsnet's improved default:
  the rotation-vector orientation error (no wrap), the goal in the base frame with the
  TCP's convention (tool down = roll pi) and today's FCI limits (panda_limits.yaml). The
  thesis ran 5.4 and B with its earlier guidance (5.4: appendices A.1.1, A.2.2); the base
  case and the with_joint_term/no_joint_term pair use vsnet's B-spline and LOS. Variants
  thesis_with_joint_term and thesis_no_joint_term are the thesis as its text allows: the
  rough path as discrete waypoints (trajectory polyline, guidance waypoint_los: yaw =
  arctan(y / x) on the rough path as eq. A.9 prints it (yaw_target arctan; in front of the
  base, x > 0, it equals atan2(y, x)), the goal's angles on the last 0.1 m, Euler differences
  that wrap), qp_soft kappa 2 > gamma 1 (A.2.2), the goal in the thesis's convention
  (tool down = [0, 0, psi], robot.tool turned pi about the TCP's x axis) and Table 1.1's
  joint limits (panda_limits_thesis.yaml). They are 5.4.2's own experiment, not the mirror
  of 5.4.1: the thesis says only that the robot was put in a start configuration paired
  with a goal position so that joint 1 reaches its positive limit without the term, and that
  with it "joints 3 and 4 perform the largest adjustments" with "somewhat large increases in
  joint velocities". The start is wound: joint 1 at 2.3 rad (0.6 from its limit) with joint 3
  turned back to -2.0 and joint 2 at 0, so that the two axes line up and the tool is in
  front of the robot (bearing 0.3 rad, 0.55 m out, yaw below pi/2: no Euler wrap); the goal
  is 0.6 rad further round and farther out (bearing 0.9 rad, 0.65 m, 0.30 m high). Measured:
  without the term the least-norm motion shares the turn between joints 1 and 3 and joint 1
  reaches its limit at about 1.0 s (limit_violation); with it joint 3 unwinds (-2.0 to
  -0.93 rad), joint 1 turns away from its limit (2.30 to 1.67 rad) and the goal is reached;
  joint 3 departs most from the run without the term and its speed rises from about 0.3 to
  2.07 rad/s (the thesis: "somewhat large increases in joint velocities"). Joint 4 is not
  reproduced, and why: it departs by about 0.01 rad only over the two runs' common 1.03 s.
  Joint 4 alone sets the shoulder-wrist distance, and the wrist is fixed by the tool's
  pose; the two runs follow the same rough path with A.9's orientation (roll 0, pitch 0,
  yaw arctan(y / x)) tracked with kappa > gamma, so joint 4 can only depart where the term
  overrides the tracking and moves the tool off its path or orientation. The thesis
  reports neither for 5.4.2 (no cross-track or orientation figures) and lists neither its
  start nor its goal; over the whole run with the term joint 4 moves 0.48 rad (joint 3:
  1.08, joint 2: 0.51), as the goal is farther out. kappa 2 is vsnet's number for A.2.2's
  "larger than gamma"; with 5.4's kappa 1 the outcomes and the joint ranking are the same
  (measured).
robot:
  initial_q: [2.2, 0.2, 0, -1.9, 0, 2.1, 0.785398]
world:
  ground: true
  obstacles:   # the chapter 5 cell of Figure 5.2, as in 5_1_2_obstacles
    - {name: euro_pallet, box: [1.2, 0.8, 0.144], pose: {xyz: [0.75, 0.0, 0.072]}}
    - {name: control_box, box: [0.36, 0.48, 0.18], pose: {xyz: [-0.55, 0.0, 0.09]}}
    - {name: box_a, box: [0.12, 0.12, 0.28], pose: {xyz: [0.40, -0.22, 0.284]}}
    - {name: box_b, box: [0.12, 0.12, 0.28], pose: {xyz: [0.56, -0.12, 0.284]}}
    - {name: pole, cylinder: {radius: 0.03, length: 0.85}, pose: {xyz: [0.20, -0.45, 0.425]}}
map:
  voxel_size: 0.02
  bounds: {min: [-1.0, -1.0, 0.0], max: [1.0, 1.0, 1.3]}
  robot_base_as_obstacle: true
task:
  goal: {xyz: [-0.4398, -0.4155, 0.293], rpy: [3.14159265, 0, -2.3832]}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 30
pipeline:   # the chapter 5 parameters with the 5.4 exceptions: v_max 0.3, kappa 1
  planner: {plugin: edt_astar, params: {v_max: 0.3, v_min: 0.04}}
  trajectory: {plugin: relaxed_bspline}
  guidance: {plugin: los, params: {v_max: 0.3, v_min: 0.04, orientation_gain: constant, k_w: 1}}
  controller:
    plugin: qp_soft
    params: {gamma: 1, kappa: 1, kappa_mode: constant, mu: 0.002, joint_term: exponential, chi: 1, lambda: 8, c: 1000, collision_avoidance: none}
variants:
  with_joint_term: {}
  no_joint_term: {pipeline: {controller: {params: {joint_term: none}}}}
  thesis_with_joint_term:
    robot: {initial_q: [2.3, 0.0, -2.0, -2.0, 0.0, 2.0, 0.785398], limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [3.14159265, 0, 0]}}
    task: {goal: {xyz: [0.404, 0.509, 0.30], rpy: [0, 0, 0.9]}}
    pipeline:
      trajectory: {plugin: polyline}
      guidance: {plugin: waypoint_los, params: {euler_difference: raw, yaw_target: arctan}}
      controller: {params: {kappa: 2}}
  thesis_no_joint_term:
    robot: {initial_q: [2.3, 0.0, -2.0, -2.0, 0.0, 2.0, 0.785398], limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [3.14159265, 0, 0]}}
    task: {goal: {xyz: [0.404, 0.509, 0.30], rpy: [0, 0, 0.9]}}
    pipeline:
      trajectory: {plugin: polyline}
      guidance: {plugin: waypoint_los, params: {euler_difference: raw, yaw_target: arctan}}
      controller: {params: {kappa: 2, joint_term: none}}
