name: under_table
description: >
  Whole-arm suite (issue 15): a pick under a table (top at 0.40-0.44 m):
  the tool, horizontal, reaches 15 cm under the top's front edge, 18 cm
  above the floor. Layout is ours.
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - {name: table_top, box: [0.5, 0.9, 0.04], pose: {xyz: [0.70, 0.0, 0.42]}}
    - {name: leg_front_left, box: [0.04, 0.04, 0.40], pose: {xyz: [0.47, 0.43, 0.20]}}
    - {name: leg_front_right, box: [0.04, 0.04, 0.40], pose: {xyz: [0.47, -0.43, 0.20]}}
    - {name: leg_back_left, box: [0.04, 0.04, 0.40], pose: {xyz: [0.93, 0.43, 0.20]}}
    - {name: leg_back_right, box: [0.04, 0.04, 0.40], pose: {xyz: [0.93, -0.43, 0.20]}}
map:
  voxel_size: 0.02
  bounds: {min: [-1.0, -1.0, 0.0], max: [1.2, 1.0, 1.3]}
  robot_base_as_obstacle: true
task:
  goal: {xyz: [0.62, 0.05, 0.18], rpy: [0, 1.5707963, 0]}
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
