name: thesis_b_1_j3_positive
description: >
  Thesis appendix B.1 (Figures B.1-B.4): joint 3 starts at 2.3 rad with joint
  2 near 0, so joints 1 and 3 turn about nearly the same axis, and the goal
  is the start pose turned 1.5 rad about the base's z axis. The least-norm
  motion shares the turn between joints 1 and 3 and drives joint 3 into its
  positive limit: without the joint term the run ends there
  (limit_violation, joint 3); with the exponential term (eq. 4.42) joint 1
  takes over the turn and the goal is reached. In the full chapter 5 cell
  with the 5.4 parameters (v_max 0.3, kappa 1). The start pose and goal are
  ours: the thesis does not list its pairs.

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
  own target at the goal position, [0, 0, arctan(y / x)] = [0, 0, 0.9458] (tool straight
  down: the base goal's tilt is the start's, and 5.4 names "a specific goal position"
  only), and the start is the base pair's with joint 7 turned by -pi (0.785 to -2.356
  rad), so that the tool starts facing the base, on A.9's yaw. Measured: without the term
  joint 3 reaches its upper limit at 1.4 s (limit_violation, joint 3); with it the goal
  is reached without contact, joint 1 takes over the turn and joint 5 departs more than
  every joint but 1 and 3 (the thesis: "joint 5 might be compensating for joint 3"). Not
  as in the thesis: the fastest joint rises from 0.87 to 2.07 rad/s (the thesis: no
  "large shifts in joint acceleration"). What fails otherwise (measured): with atan2(y,
  x) the target wraps where the tool crosses the robot's back (bearing pi, above the
  control box), w_ref_z flips between +-w_max, the tool stalls there and, with the term,
  the hand is driven into the control box (collision).
robot:
  initial_q: [0.3, 0.1, 2.3, -1.9, 0, 2.1, 0.785398]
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
  goal: {xyz: [-0.3475, -0.4816, 0.4537], rpy: [-3.06436, -0.26599, -2.20104]}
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
    robot: {initial_q: [0.3, 0.1, 2.3, -1.9, 0, 2.1, -2.356195], limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [3.14159265, 0, 0]}}
    task: {goal: {rpy: [0, 0, 0.9458]}}
    pipeline:
      trajectory: {plugin: polyline}
      guidance: {plugin: waypoint_los, params: {euler_difference: raw, yaw_target: arctan}}
      controller: {params: {kappa: 2}}
  thesis_no_joint_term:
    robot: {initial_q: [0.3, 0.1, 2.3, -1.9, 0, 2.1, -2.356195], limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [3.14159265, 0, 0]}}
    task: {goal: {rpy: [0, 0, 0.9458]}}
    pipeline:
      trajectory: {plugin: polyline}
      guidance: {plugin: waypoint_los, params: {euler_difference: raw, yaw_target: arctan}}
      controller: {params: {kappa: 2, joint_term: none}}
