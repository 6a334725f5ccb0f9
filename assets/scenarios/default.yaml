name: default
description: >
  From the Panda's ready pose to a goal about 40 cm away, tool pointing down,
  with the ground and one box off to the side of the path, through the
  thesis's security net (named below; before issue 15 it was the default).
  Without the pipeline block the same task runs the default pipeline of
  today (rrt_connect, joint_profile, joint_track, qp_soft).
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - {name: side_box, box: [0.2, 0.2, 0.3], pose: {xyz: [0.45, 0.35, 0.15]}}
task:
  goal: {xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}
  approach: {direction: [0, 0, -1], distance: 0.10}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 20
pipeline:
  planner: {plugin: edt_astar}
  trajectory: {plugin: relaxed_bspline}
  guidance: {plugin: los}
  controller: {plugin: qp_soft}
