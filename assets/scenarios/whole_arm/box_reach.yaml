name: box_reach
description: >
  Whole-arm suite (issue 15): an open box (0.28 x 0.28 m inside, walls
  0.22 m high) on a table; the tool, pointing down, reaches to 6 cm above
  the box's floor, the hand between the walls. Layout is ours.
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - {name: table, box: [0.6, 0.8, 0.04], pose: {xyz: [0.55, 0.0, 0.18]}}
    - {name: box_front, box: [0.02, 0.30, 0.22], pose: {xyz: [0.39, 0.0, 0.31]}}
    - {name: box_back, box: [0.02, 0.30, 0.22], pose: {xyz: [0.69, 0.0, 0.31]}}
    - {name: box_left, box: [0.30, 0.02, 0.22], pose: {xyz: [0.54, 0.15, 0.31]}}
    - {name: box_right, box: [0.30, 0.02, 0.22], pose: {xyz: [0.54, -0.15, 0.31]}}
map:
  voxel_size: 0.02
  bounds: {min: [-1.0, -1.0, 0.0], max: [1.2, 1.0, 1.3]}
  robot_base_as_obstacle: true
task:
  goal: {xyz: [0.54, 0.0, 0.28], rpy: [3.14159265, 0, 0]}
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
