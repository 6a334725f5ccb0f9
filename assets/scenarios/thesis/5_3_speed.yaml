name: thesis_5_3_speed
description: >
  Thesis 5.3 (Figures 5.17-5.18), trajectory tracking at two speeds: from
  the ready pose over two via points above the free half of the pallet to
  the 5.1 place pose, approached from above over 10 cm, in the full chapter
  5 cell. Each via point is a corner of the planned path, which the relaxed
  B-spline rounds into a high-curvature section (at most about 185 1/m, computed by scripts/reproduce, at the first
  via point). Variant v015 follows the curve at v_max 0.15 m/s, v030 at
  0.3 m/s (guidance only: the planner and hence the curve are the same):
  at 0.3 the tool leaves the curve by over a centimetre in the first bend,
  at 0.15 by about a millimetre (its largest cross-track, about 7 mm, is
  the start-up of the first 0.2 m, where the 0.3 run has about 4 mm).
  The path is ours.

  Thesis's and vsnet's: the task, the chapter 5 parameters and the pipeline (A*, relaxed
  B-spline, LOS, soft QP) are the thesis's; the cell's geometry, start and goal are
  vsnet's (the thesis's figures are missing). The base case is vsnet's improved default:
  the rotation-vector orientation error (no wrap), the goal in the base frame with the
  TCP's convention (tool down = roll pi) and today's FCI limits (panda_limits.yaml).
  Variants thesis_v015 and thesis_v030 are the thesis as its text allows: the Euler
  roll-pitch-yaw difference of eq. 4.12 (los orientation_error: euler, which wraps at
  +-pi, section 6.3), the goal in the thesis's convention, Theta_goal = [0, 0, 0] for
  tool down (robot.tool turned pi about the TCP's x axis, so the wrap sits at tool up,
  not at the goal), and Table 1.1's joint limits (panda_limits_thesis.yaml:
  its soft position rows, joint 4's upper 0.0175 rad against the URDF's -0.0698, and its velocity, acceleration and jerk rows).
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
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
  goal: {xyz: [0.45, -0.40, 0.30], rpy: [3.14159265, 0, 0]}
  via: [[0.55, 0.30, 0.40], [0.40, 0.30, 0.55]]
  approach: {direction: [0, 0, -1], distance: 0.10}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 40
pipeline:   # the chapter 5 parameters
  planner: {plugin: edt_astar, params: {v_max: 0.15, v_min: 0.04}}
  trajectory: {plugin: relaxed_bspline}
  guidance: {plugin: los, params: {v_max: 0.15, v_min: 0.04, orientation_gain: sqrt_progress, k_w: 1}}
  controller:
    plugin: qp_soft
    params: {gamma: 1, kappa: 1, kappa_mode: sqrt_progress, mu: 0.002, joint_term: exponential, chi: 1, lambda: 8, c: 1000, collision_avoidance: none}
variants:
  v015: {}
  v030: {pipeline: {guidance: {params: {v_max: 0.3}}}}
  thesis_v015:
    robot: {limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [3.14159265, 0, 0]}}
    task: {goal: {rpy: [0, 0, 0]}}
    pipeline: {guidance: {params: {orientation_error: euler}}}
  thesis_v030:
    robot: {limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [3.14159265, 0, 0]}}
    task: {goal: {rpy: [0, 0, 0]}}
    pipeline: {guidance: {params: {orientation_error: euler, v_max: 0.3}}}
