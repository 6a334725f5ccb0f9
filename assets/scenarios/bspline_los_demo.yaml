name: bspline_los_demo
description: >
  The thesis's pipeline from trajectory on, in the chapter 5.1.1 cell: a
  pick-and-place from the ready pose over a via point to a place pose above
  the pallet, approached from above over 10 cm. The edt_astar waypoints
  (start -> via -> approach point -> goal) are smoothed into a relaxed
  cubic B-spline (4.2.2), which cuts the corners, and followed with the
  line-of-sight guidance (4.3), speed scaled by the distance field, by the
  damped least-squares controller. Reports the cross-track error of a
  simulated arm against the curve. Variant `straight_line` uses straight
  legs sampled every 2 cm instead; `polyline_pursuit` the baseline
  trajectory and guidance; `euler` the thesis's Euler-angle orientation
  error, which on `euler_straight_line` meets the roll wrap at pi (w_ref
  jumps, the arm turns the long way round and touches the pallet).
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
  via: [[0.55, 0.0, 0.45]]
  approach: {direction: [0, 0, -1], distance: 0.10}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 40
pipeline:
  planner: {plugin: edt_astar}
  trajectory: {plugin: relaxed_bspline}
  guidance: {plugin: los}
  controller: {plugin: dls}
variants:
  straight_line: {pipeline: {planner: {plugin: straight_line}}}
  low_place: {task: {goal: {xyz: [0.45, -0.40, 0.20]}}}   # 5.6 cm above the pallet top
  polyline_pursuit: {pipeline: {trajectory: {plugin: polyline}, guidance: {plugin: pursuit}}}
  fast: {pipeline: {guidance: {params: {v_max: 0.3}}}}
  euler: {pipeline: {guidance: {params: {orientation_error: euler}}}}
  euler_straight_line: {pipeline: {planner: {plugin: straight_line}, guidance: {params: {orientation_error: euler}}}}
  brute_force_s_star: {pipeline: {guidance: {params: {s_star: brute_force}}}}
