name: cage
description: >
  Whole-arm suite (issue 15): a cage of bars (1 cm radius) between a floor
  and a roof; the tool, horizontal, enters through the front between the
  front bars, above the low cross bar, to the middle of the cage. Layout is
  ours.
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - {name: cage_floor, box: [0.36, 0.40, 0.02], pose: {xyz: [0.58, 0.0, 0.20]}}
    - {name: cage_roof, box: [0.36, 0.40, 0.02], pose: {xyz: [0.58, 0.0, 0.62]}}
    - {name: bar_front_left, cylinder: {radius: 0.01, length: 0.42}, pose: {xyz: [0.41, 0.19, 0.41]}}
    - {name: bar_front_right, cylinder: {radius: 0.01, length: 0.42}, pose: {xyz: [0.41, -0.19, 0.41]}}
    - {name: bar_back_left, cylinder: {radius: 0.01, length: 0.42}, pose: {xyz: [0.75, 0.19, 0.41]}}
    - {name: bar_back_right, cylinder: {radius: 0.01, length: 0.42}, pose: {xyz: [0.75, -0.19, 0.41]}}
    - {name: bar_back_middle, cylinder: {radius: 0.01, length: 0.42}, pose: {xyz: [0.75, 0.0, 0.41]}}
    - {name: bar_side_left, cylinder: {radius: 0.01, length: 0.42}, pose: {xyz: [0.58, 0.19, 0.41]}}
    - {name: bar_side_right, cylinder: {radius: 0.01, length: 0.42}, pose: {xyz: [0.58, -0.19, 0.41]}}
    - {name: bar_front_low, cylinder: {radius: 0.01, length: 0.38}, pose: {xyz: [0.41, 0.0, 0.28], rpy: [1.5707963, 0, 0]}}
map:
  voxel_size: 0.02
  bounds: {min: [-1.0, -1.0, 0.0], max: [1.2, 1.0, 1.3]}
  robot_base_as_obstacle: true
task:
  goal: {xyz: [0.58, -0.05, 0.45], rpy: [0, 1.5707963, 0]}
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
