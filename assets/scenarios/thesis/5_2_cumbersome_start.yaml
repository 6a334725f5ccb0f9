name: thesis_5_2_cumbersome_start
description: >
  Thesis 5.2 (Figures 5.11-5.15), a simple pick from a cumbersome start: the
  arm leans back with joint 2 at -1.6 rad (0.16 rad from its limit) and
  joint 5 at 2.6 rad (0.30 rad from its limit), the tool high above the
  base; the pick pose is above the free half of the pallet, approached from
  above over 10 cm, in the full chapter 5 cell. The exponential joint term
  (eq. 4.42) drives joint 2 away from its limit at the start, pulling the
  tool off the path: the cross-track error peaks early (about 9 cm at
  0.4 s) and is neutralised within about 2.5 s, as in the thesis's
  Figure 5.12. Variant no_joint_term shows that the early peak is the
  joint term's (a few mm without it, joint 2 ending closer to its limit).
  Start and pick pose are ours: the thesis does not list them.

  Thesis's and vsnet's: the task, the chapter 5 parameters and the pipeline (A*, relaxed
  B-spline, LOS, soft QP) are the thesis's; the cell's geometry, start and goal are
  vsnet's (the thesis's figures are missing). The base case is vsnet's improved default:
  the rotation-vector orientation error (no wrap), the goal in the base frame with the
  TCP's convention (tool down = roll pi) and today's FCI limits (panda_limits.yaml).
  Variants thesis and thesis_no_joint_term are the thesis as its text allows: the Euler
  roll-pitch-yaw difference of eq. 4.12 (los orientation_error: euler, which wraps at
  +-pi, section 6.3) without a cap on the angular reference (w_max 100 rad/s: eq. 4.12 has
  none, vsnet's default caps at 1), the goal in the thesis's convention, Theta_goal =
  [0, 0, 0] for tool down, and Table 1.1's joint limits (panda_limits_thesis.yaml: its soft
  position rows, joint 4's upper 0.0175 rad against the URDF's -0.0698, and its velocity,
  acceleration and jerk rows). The thesis does not say which frame makes tool down [0, 0, 0];
  two do: the TCP turned pi about its x axis (Franka's home orientation, used by the other
  thesis variants) or about its y axis (the same tool-down pick, the gripper turned pi about
  the vertical). Here the y one: the start's yaw is then 2.70 rad, beyond pi/2, where the
  Euler difference used as an angular velocity turns roll the wrong way, towards the wrap,
  and roll does wrap (at about 1.6 s, w_ref_x steps by about -1.9 rad/s) while the error is
  still large: a second cross-track rise follows the first peak (about 32 mm at 1.7 s against
  the thesis's 6 cm at about 4 s), then pitch passes pi/2 and the angles switch branch.
  Without the joint term joint 5 runs into its limit at 0.4 s (the thesis: joints 5 and 2
  are the ones at risk). Variant thesis_tool_x is the x frame: roll starts 0.21 rad below pi,
  the error takes it the short way, no wrap and one peak, as the improved default.
  Not reproduced, and why. (1) The wrap's time: the thesis sees the x-direction jump at
  about 4 s, after the first deviation is neutralised (within 2.5 s); here roll wraps at
  about 1.6 s, while the first deviation is still about 2 cm. The time is set by how far
  roll starts from +-pi (0.21 rad here) and by how fast kappa(s) = sqrt(s*/L) (eq. 4.13,
  the guidance gain and the QP weight) grows along the path; the thesis gives neither its
  start configuration nor its path (Figures 5.9-5.11 are missing), so no start can be
  taken from its text, and a start chosen to put the wrap at 4 s would be a fit. (2) The
  oscillating translational references after 2.5 s (section 6.3: "when the linear
  combination between v_t and v_e in (4.11) has reached some sort of unstable
  equilibrium"): vsnet's simulated arm executes each command exactly, without the real
  robot's measurement noise and latency, and the thesis gives no c1 or lookahead. Without
  a lag the cross-track loop overshoots each tick only when c1 |v| dt > 1 and never
  settles when it exceeds 2 (c1 above about 6,700 and 13,000 1/m at 0.15 m/s; a latency
  of a few ticks would lower both), and then the reference chatters from the start
  wherever the cross-track error is small, not only after 2.5 s (measured, --set pipeline.guidance.params.c1=20000: v_ref's components turn
  5017 times in the first 2.5 s, 16234 after; at c1 20, 21 and 14); scripts/reproduce
  counts them for this variant.
robot:
  initial_q: [0, -1.6, 0, -2.0, 2.6, 2.5, 0.785398]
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
  goal: {xyz: [0.50, 0.25, 0.30], rpy: [3.14159265, 0, 0]}
  approach: {direction: [0, 0, -1], distance: 0.10}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 30
pipeline:   # the chapter 5 parameters
  planner: {plugin: edt_astar, params: {v_max: 0.15, v_min: 0.04}}
  trajectory: {plugin: relaxed_bspline}
  guidance: {plugin: los, params: {v_max: 0.15, v_min: 0.04, orientation_gain: sqrt_progress, k_w: 1}}
  controller:
    plugin: qp_soft
    params: {gamma: 1, kappa: 1, kappa_mode: sqrt_progress, mu: 0.002, joint_term: exponential, chi: 1, lambda: 8, c: 1000, collision_avoidance: none}
variants:
  no_joint_term: {pipeline: {controller: {params: {joint_term: none}}}}
  thesis:
    robot: {limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [0, 3.14159265, 0]}}
    task: {goal: {rpy: [0, 0, 0]}}
    pipeline: {guidance: {params: {orientation_error: euler, w_max: 100}}}
  thesis_no_joint_term:
    robot: {limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [0, 3.14159265, 0]}}
    task: {goal: {rpy: [0, 0, 0]}}
    pipeline: {guidance: {params: {orientation_error: euler, w_max: 100}}, controller: {params: {joint_term: none}}}
  thesis_tool_x:
    robot: {limits: bundled:robots/panda_limits_thesis.yaml, tool: {parent: panda_hand_tcp, xyz: [0, 0, 0], rpy: [3.14159265, 0, 0]}}
    task: {goal: {rpy: [0, 0, 0]}}
    pipeline: {guidance: {params: {orientation_error: euler, w_max: 100}}}
