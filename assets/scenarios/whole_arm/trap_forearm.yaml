name: trap_forearm
description: >
  Whole-arm suite (issue 15), an arm trap: the tool swings from right to left in front of the robot; a ball sits where the forearm sweeps, 0.3 m above the tool's path. The tool's own path is
  clear of it; the arm's is not. Layout is ours.
robot:
  initial_q: [-0.9, 0.4, 0, -1.6, 0, 2.0, 0.785]
world:
  ground: true
  obstacles:
    - {name: ball, sphere: 0.06, pose: {xyz: [0.583, 0.0, 0.627]}}
map:
  voxel_size: 0.02
  bounds: {min: [-1.0, -1.0, 0.0], max: [1.2, 1.0, 1.3]}
  robot_base_as_obstacle: true
task:
  goal: {xyz: [0.417, 0.525, 0.297], rpy: [3.14159265, 0, 0.9004]}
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
