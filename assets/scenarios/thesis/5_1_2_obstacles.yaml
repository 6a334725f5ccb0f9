name: thesis_5_1_2
description: >
  Thesis 5.1.2, the same pick and place as thesis_5_1_1 with significant
  obstacles: two boxes of similar size and a pole on the pallet, placed so
  that the path of thesis_5_1_1 would collide. The planner must find another
  path and keep clear.
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - {name: euro_pallet, box: [1.2, 0.8, 0.144], pose: {xyz: [0.75, 0.0, 0.072]}}
    - {name: control_box, box: [0.36, 0.48, 0.18], pose: {xyz: [-0.55, 0.0, 0.09]}}
    - {name: box_a, box: [0.12, 0.12, 0.28], pose: {xyz: [0.40, -0.22, 0.284]}}
    - {name: box_b, box: [0.12, 0.12, 0.28], pose: {xyz: [0.56, -0.12, 0.284]}}
    - {name: pole, cylinder: {radius: 0.03, length: 0.70}, pose: {xyz: [0.20, -0.45, 0.494]}}
map:
  voxel_size: 0.02
  bounds: {min: [-1.0, -1.0, 0.0], max: [1.0, 1.0, 1.3]}
  robot_base_as_obstacle: true
task:
  goal: {xyz: [0.45, -0.40, 0.30], rpy: [3.14159265, 0, 0]}
  approach: {direction: [0, 0, -1], distance: 0.10}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 40
pipeline:
  planner: {plugin: edt_astar}
  trajectory: {plugin: polyline}
  guidance: {plugin: pursuit}
  controller: {plugin: dls}
