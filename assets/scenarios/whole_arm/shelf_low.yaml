name: shelf_low
description: >
  Whole-arm suite (issue 15): the shelf of shelf_middle; the tool,
  horizontal, reaches 10 cm deep into the lowest compartment (0.25-0.50 m),
  the wrist under the 0.50 m board. Layout is ours.
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - {name: board_1, box: [0.32, 0.84, 0.02], pose: {xyz: [0.76, 0.0, 0.25]}}
    - {name: board_2, box: [0.32, 0.84, 0.02], pose: {xyz: [0.76, 0.0, 0.50]}}
    - {name: board_3, box: [0.32, 0.84, 0.02], pose: {xyz: [0.76, 0.0, 0.75]}}
    - {name: board_4, box: [0.32, 0.84, 0.02], pose: {xyz: [0.76, 0.0, 1.00]}}
    - {name: wall_left, box: [0.32, 0.02, 1.0], pose: {xyz: [0.76, 0.43, 0.5]}}
    - {name: wall_right, box: [0.32, 0.02, 1.0], pose: {xyz: [0.76, -0.43, 0.5]}}
map:
  voxel_size: 0.02
  bounds: {min: [-1.0, -1.0, 0.0], max: [1.2, 1.0, 1.3]}
  robot_base_as_obstacle: true
task:
  goal: {xyz: [0.60, -0.10, 0.38], rpy: [0, 1.5707963, 0]}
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
