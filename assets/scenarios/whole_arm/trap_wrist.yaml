name: trap_wrist
description: >
  Whole-arm suite (issue 15), an arm trap: the tool reaches out and down; a ball sits over the tool's path where the wrist rises as the arm stretches. The tool's own path is
  clear of it; the arm's is not. Layout is ours.
robot:
  initial_q: [0.2, -0.3, 0, -2.2, 0, 1.9, 0.785]
world:
  ground: true
  obstacles:
    - {name: ball, sphere: 0.05, pose: {xyz: [0.52, 0.1, 0.80]}}
map:
  voxel_size: 0.02
  bounds: {min: [-1.0, -1.0, 0.0], max: [1.2, 1.0, 1.3]}
  robot_base_as_obstacle: true
task:
  goal: {xyz: [0.688, 0.139, 0.314], rpy: [3.14159265, 0, 0.2004]}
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
