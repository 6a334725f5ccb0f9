name: table_pick
description: >
  Whole-arm suite (issue 15): a pick between two bottles and a crate on a
  table; the tool, pointing down, goes to 5 cm above the table top. Layout
  is ours.
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - {name: table, box: [0.7, 1.0, 0.04], pose: {xyz: [0.55, 0.0, 0.20]}}
    - {name: bottle_a, cylinder: {radius: 0.04, length: 0.26}, pose: {xyz: [0.50, 0.14, 0.35]}}
    - {name: bottle_b, cylinder: {radius: 0.04, length: 0.26}, pose: {xyz: [0.62, -0.12, 0.35]}}
    - {name: crate, box: [0.14, 0.14, 0.16], pose: {xyz: [0.40, -0.05, 0.30]}}
map:
  voxel_size: 0.02
  bounds: {min: [-1.0, -1.0, 0.0], max: [1.2, 1.0, 1.3]}
  robot_base_as_obstacle: true
task:
  goal: {xyz: [0.56, 0.02, 0.27], rpy: [3.14159265, 0, 0.5]}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 20
pipeline:
  planner: {plugin: rrt_connect}
  trajectory: {plugin: joint_profile}
  guidance: {plugin: joint_track}
  controller: {plugin: qp_soft}
variants:
  whole_arm: {}
  ompl:  # the same whole-arm pipeline, OMPL's RRTConnect as the planner (second opinion)
    pipeline:
      planner: {plugin: ompl}
  thesis:
    pipeline:
      planner: {plugin: edt_astar}
      trajectory: {plugin: relaxed_bspline}
      guidance: {plugin: los}
      controller: {plugin: qp_soft}
