name: trap_elbow
description: >
  Whole-arm suite (issue 15), an arm trap: the tool swings from the right of the robot to its left, 0.31 m above the floor; a ball hangs where the elbow passes when the arm turns about joint 1 alone. The tool's own path is
  clear of it; the arm's is not. Layout is ours.
robot:
  initial_q: [-1.2, 0.1, 0, -2.0, 0, 2.1, 0.785]
world:
  ground: true
  obstacles:
    - {name: ball, sphere: 0.07, pose: {xyz: [0.114, 0.0, 0.749]}}
map:
  voxel_size: 0.02
  bounds: {min: [-1.0, -1.0, 0.0], max: [1.2, 1.0, 1.3]}
  robot_base_as_obstacle: true
task:
  goal: {xyz: [0.208, 0.536, 0.306], rpy: [3.14159265, 0, 1.2004]}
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
