name: whole_arm_pole
description: >
  Whole-arm avoidance (issue 9, beyond the thesis): the tool comes in from
  far out in front to a point close to the robot, tool pointing down, and
  the arm folds: its upper arm swings back over the base, where a pole
  hangs from above (its end 0.5 m above the floor). The tool's path stays
  in front of the robot, well clear of the pole; the upper arm does not.
  qp_soft without dampers (the thesis) drives link 3 into the pole; with a
  velocity damper on every link-obstacle pair the redundancy moves the
  elbow aside and the goal is reached. The layout is ours; moving the pole
  by several centimetres (e.g. to [-0.16, -0.04]) gives the same outcomes.
robot:
  initial_q: [0.3, 0.5, 0, -1.6, 0, 2.1, 0.785398]
world:
  ground: true
  obstacles:
    - {name: pole, cylinder: {radius: 0.03, length: 0.8}, pose: {xyz: [-0.17, 0.03, 0.9]}}
map:
  voxel_size: 0.02
  bounds: {min: [-1.0, -1.0, 0.0], max: [1.0, 1.0, 1.3]}
  robot_base_as_obstacle: true
task:
  goal: {xyz: [0.396, -0.123, 0.255], rpy: [3.14159265, 0, -0.3]}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 30
pipeline:
  planner: {plugin: edt_astar}
  trajectory: {plugin: relaxed_bspline}
  guidance: {plugin: los}
  controller: {plugin: qp_soft, params: {collision_avoidance: velocity_damper}}
variants:
  damper: {}
  thesis: {pipeline: {controller: {params: {collision_avoidance: none}}}}
