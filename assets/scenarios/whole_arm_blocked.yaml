name: whole_arm_blocked
description: >
  Whole-arm avoidance where the arm cannot pass (issue 9): the tool sweeps
  low in front of the robot from one side to the other, tool pointing
  down, under a pole that hangs from above (its end 0.55 m above the
  floor). The tool's path passes 0.3 m below the pole's end, but the
  forearm sweeps through it, and going around would take a global motion
  (elbow under the pole's end and back up) that a local controller does
  not plan. qp_soft without dampers (the thesis) hits the pole with the
  forearm; with dampers the arm stops short, still clear of the pole, and
  the run ends in a timeout instead of a collision.
robot:
  initial_q: [0.7, 0.3, 0, -2.0, 0, 2.3, 0.785398]
world:
  ground: true
  obstacles:
    - {name: pole, cylinder: {radius: 0.03, length: 0.75}, pose: {xyz: [0.28, 0.0, 0.925]}}
map:
  voxel_size: 0.02
  bounds: {min: [-1.0, -1.0, 0.0], max: [1.0, 1.0, 1.3]}
  robot_base_as_obstacle: true
task:
  goal: {xyz: [0.46, -0.388, 0.206], rpy: [3.14159265, 0, -0.7]}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 15
pipeline:
  planner: {plugin: edt_astar}
  trajectory: {plugin: relaxed_bspline}
  guidance: {plugin: los}
  controller: {plugin: qp_soft, params: {collision_avoidance: velocity_damper}}
variants:
  damper: {}
  thesis: {pipeline: {controller: {params: {collision_avoidance: none}}}}
