name: thesis_5_4_1_j1_negative
description: >
  Thesis 5.4.1 (Figures 5.19-5.22): joint 1 starts at -2.2 rad with the arm
  reaching behind the robot, and the goal lies a further 1.7 rad around the
  base at the same radius and height, tool pointing down. The least-norm
  motion turns joint 1 into its negative limit: without the joint term the
  run ends there (limit_violation, joint 1); with the exponential term
  (eq. 4.42) joints 2, 3 and 5 take over the turn and the goal is reached.
  In the full chapter 5 cell with the 5.4 parameters (v_max 0.3, kappa 1).
  The start pose and goal are ours: the thesis does not list its pairs.

  Thesis's and vsnet's: the task, the chapter 5 parameters and the pipeline (A*, relaxed
  B-spline, LOS, soft QP) are the thesis's; the cell's geometry, start and goal are
  vsnet's (the thesis's figures are missing). The base case is vsnet's improved default:
  the rotation-vector orientation error (no wrap), the goal in the base frame with the
  TCP's convention (tool down = roll pi) and today's FCI limits (panda_limits.yaml). The
  thesis ran 5.4 and B with its earlier guidance (5.4: appendices A.1.1, A.2.2); the base
  case and the with_joint_term/no_joint_term pair use vsnet's B-spline and LOS. Variants
  thesis_with_joint_term and thesis_no_joint_term are the thesis as its text allows: the
  rough path as discrete waypoints (trajectory polyline, guidance waypoint_los), A.2.2's
  rough-path angles roll 0, pitch 0, yaw psi_d = arctan(y / x) as eq. A.9 prints it
  (yaw_target arctan: in [-pi/2, pi/2], so behind the base the tool faces the base and
  the target is continuous across the robot's back), the goal's angles on the last 0.1 m,
  Euler differences that wrap (euler_difference raw), qp_soft kappa 2 > gamma 1 (A.2.2:
  "kappa was a constant set to a larger number than gamma"; the 2 is vsnet's), the goal in
  the thesis's convention (tool down = [0, 0, psi], robot.tool turned pi about the TCP's x
  axis) and Table 1.1's limits (panda_limits_thesis.yaml).
  vsnet's choices there, each read from the thesis's text: the goal orientation is eq. A.9's
  own target at the goal position, [0, 0, arctan(y / x)] = [0, 0, -0.757] (5.4 names
  "a specific goal position" only), and the start is the base pair's with joint 7 turned
  by -pi (0.785 to -2.356 rad), so that the tool starts on A.9's target (facing the base)
  instead of a half turn from it. Measured: without the term joint 1 reaches its lower
  limit at 2.8 s (limit_violation, joint 1); with it the goal is reached and joints 2, 3
  and 5 depart most from the run without (the thesis: "joints 3, 5, and 2 correct for
  most of the necessary adjustment"). Not as in the thesis: the two runs' joint 1 part
  at 0.09 s, not after 2 s, and the fastest joint rises from 0.85 to 2.07 rad/s (the
  thesis: "only minor adjustments"); the thesis lists neither its start nor its goal.
  What fails otherwise (measured): atan2(y, x), vsnet's earlier reading of A.9 ("the
  end-effector would ideally face away from the base"), wraps from -pi to pi where the
  tool crosses the robot's back and w_ref_z jumps to +w_max the wrong way round: both
  runs end at joint 7's limit (variant thesis_atan2_no_joint_term keeps that, section
  6.3's wrap in yaw); arctan with the base pair's start begins with a half turn of the
  hand on joint 7, after which joint 1 no longer reaches its limit; arctan with the
  goal facing away (yaw 2.3832): the run with the term ends in a half turn on the fine
  path into joint 7's limit.
robot:
  initial_q: [-2.2, 0.2, 0, -1.9, 0, 2.1, 0.785398]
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
  goal: {xyz: [-0.4398, 0.4155, 0.293], rpy: [3.14159265, 0, 2.3832]}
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
    robot: {initial_q: [-2.2, 0.2, 0, -1.9, 0, 2.1, -2.356195], limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [3.14159265, 0, 0]}}
    task: {goal: {rpy: [0, 0, -0.757]}}
    pipeline:
      trajectory: {plugin: polyline}
      guidance: {plugin: waypoint_los, params: {euler_difference: raw, yaw_target: arctan}}
      controller: {params: {kappa: 2}}
  thesis_no_joint_term:
    robot: {initial_q: [-2.2, 0.2, 0, -1.9, 0, 2.1, -2.356195], limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [3.14159265, 0, 0]}}
    task: {goal: {rpy: [0, 0, -0.757]}}
    pipeline:
      trajectory: {plugin: polyline}
      guidance: {plugin: waypoint_los, params: {euler_difference: raw, yaw_target: arctan}}
      controller: {params: {kappa: 2, joint_term: none}}
  # vsnet's earlier reading of A.9, atan2(y, x), on the base pair's start and goal (section 6.3's wrap, in yaw)
  thesis_atan2_no_joint_term:
    robot: {limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [3.14159265, 0, 0]}}
    task: {goal: {rpy: [0, 0, 2.3832]}}
    pipeline:
      trajectory: {plugin: polyline}
      guidance: {plugin: waypoint_los, params: {euler_difference: raw}}
      controller: {params: {kappa: 2, joint_term: none}}
