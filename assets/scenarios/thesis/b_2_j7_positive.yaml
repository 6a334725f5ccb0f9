name: thesis_b_2_j7_positive
description: >
  In place of the thesis's appendix B.2 (joint 4, Figures B.5-B.8), the base
  pair is a fourth pair at joint 7's positive limit (B.2's own joint-4 pair is
  the thesis variants, below): from the ready pose with joint
  7 at 2.3 rad to a goal 0.27 m to the left whose tool yaw the natural
  motion (joint 1 turning 0.5 rad towards the goal) can only reach with
  joint 7 at 3.15 rad, 0.25 rad past its limit. Without the joint term the
  run ends at joint 7's limit (limit_violation, joint 7); with the
  exponential term (eq. 4.42) joints 1, 3 and 5 swing the elbow round
  (joint 1 by about -1.2 rad, joints 3 and 5 by about +1 rad) while joint 7
  barely moves (it stays 0.52 rad short of its limit), and the goal is
  reached. The outcome is graded by the goal: a yaw
  needing joint 7 at 2.95 rad is reached without the term too, 0.05 rad
  from the limit; 3.05 fails without it. In the full chapter 5 cell with
  the 5.4 parameters (v_max 0.3, kappa 1). Start and goal are ours.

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
  joint limits (panda_limits_thesis.yaml: joint 4's upper limit 0.0175 rad). They are
  B.2's own experiment, at joint 4, which a pair can make the joint at risk after all: joint 4
  sets the shoulder-wrist distance, which is largest at joint 4 = -0.45 rad (0.719 m) and
  shrinks on both sides, so an arm started on the straight side of that maximum (joint 4 at
  -0.3 rad, stretched forwards and down, the tool 0.72 m out) straightens further, joint 4
  rising, as the wrist comes closer. The goal is closer in and to the left (0.55, 0.15,
  0.45). Measured: without the term joint 4 reaches its upper limit at 0.25 s
  (limit_violation); with it joint 4 folds the other way, through the maximum (-0.3 to -1.73
  rad), and the goal is reached; joint 5 departs least from the run without the term (the
  thesis: "all joints except joint 5 are adjusted"); the fastest joint turns at 2.07 rad/s
  with the term and 1.98 without (the thesis: "only minor velocity adjustments"). The base
  pair stays at joint 7 (the scenario's name).
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 2.3]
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
  goal: {xyz: [0.4171, 0.2279, 0.4859], rpy: [-3.10652, 0.03564, -1.86397]}   # FK of [0.5, -0.3, 0, -2.0, 0, 1.75, 3.15]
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
    robot: {initial_q: [0, 0.9, 0, -0.3, 0, 1.2, 0.785398], limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [3.14159265, 0, 0]}}
    task: {goal: {xyz: [0.55, 0.15, 0.45], rpy: [0, 0, 0.266]}}
    pipeline:
      trajectory: {plugin: polyline}
      guidance: {plugin: waypoint_los, params: {euler_difference: raw, yaw_target: arctan}}
      controller: {params: {kappa: 2}}
  thesis_no_joint_term:
    robot: {initial_q: [0, 0.9, 0, -0.3, 0, 1.2, 0.785398], limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [3.14159265, 0, 0]}}
    task: {goal: {xyz: [0.55, 0.15, 0.45], rpy: [0, 0, 0.266]}}
    pipeline:
      trajectory: {plugin: polyline}
      guidance: {plugin: waypoint_los, params: {euler_difference: raw, yaw_target: arctan}}
      controller: {params: {kappa: 2, joint_term: none}}
