name: thesis_5_1_1_no_obstacles
description: >
  Thesis 5.1.1 (Figure 5.5), pick and place without significant obstacles:
  the chapter 5 cell as in Figure 5.1 (the ground, a euro pallet in front of
  the robot, the control box behind it, the robot base mapped), from the
  ready pose to a place pose above the pallet, approached from above over
  10 cm. The path is short and simple. 5_1_2_obstacles is the same task in
  the full cell of Figure 5.2, whose two boxes and pole stand on this path.
  The thesis's pipeline with the chapter 5 parameters (gamma 1, kappa(s) =
  sqrt(progress), mu 0.002, chi 1, lambda 8, c 1000, v_max 0.15, v_min
  0.04); the layout is ours (the figures are missing).

  Thesis's and vsnet's: the task, the chapter 5 parameters and the pipeline (A*, relaxed
  B-spline, LOS, soft QP) are the thesis's; the cell's geometry, start and goal are
  vsnet's (the thesis's figures are missing). The base case is vsnet's improved default:
  the rotation-vector orientation error (no wrap), the goal in the base frame with the
  TCP's convention (tool down = roll pi) and today's FCI limits (panda_limits.yaml).
  Variant thesis is the thesis as its text allows: the Euler roll-pitch-yaw difference of
  eq. 4.12 (los orientation_error: euler, which wraps at +-pi, section 6.3), the goal in
  the thesis's convention, Theta_goal = [0, 0, 0] for tool down (robot.tool turned pi
  about the TCP's x axis, so the wrap sits at tool up, not at the goal), and Table 1.1's
  joint limits (panda_limits_thesis.yaml: its soft position rows, joint 4's upper 0.0175 rad
  against the URDF's -0.0698, and its velocity, acceleration and jerk rows).
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - {name: euro_pallet, box: [1.2, 0.8, 0.144], pose: {xyz: [0.75, 0.0, 0.072]}}
    - {name: control_box, box: [0.36, 0.48, 0.18], pose: {xyz: [-0.55, 0.0, 0.09]}}
map:
  voxel_size: 0.02
  bounds: {min: [-1.0, -1.0, 0.0], max: [1.0, 1.0, 1.3]}
  robot_base_as_obstacle: true
task:
  goal: {xyz: [0.45, -0.40, 0.30], rpy: [3.14159265, 0, 0]}
  approach: {direction: [0, 0, -1], distance: 0.10}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 30
pipeline:
  planner: {plugin: edt_astar, params: {v_max: 0.15, v_min: 0.04}}
  trajectory: {plugin: relaxed_bspline}
  guidance: {plugin: los, params: {v_max: 0.15, v_min: 0.04, orientation_gain: sqrt_progress, k_w: 1}}
  controller:
    plugin: qp_soft
    params: {gamma: 1, kappa: 1, kappa_mode: sqrt_progress, mu: 0.002, joint_term: exponential, chi: 1, lambda: 8, c: 1000, collision_avoidance: none}
variants:
  thesis:
    robot: {limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [3.14159265, 0, 0]}}
    task: {goal: {rpy: [0, 0, 0]}}
    pipeline: {guidance: {params: {orientation_error: euler}}}
