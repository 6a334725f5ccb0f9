# Every block given, with relative paths, two variants and plugin params.
name: pick-place-obstacles
description: "full example: every block"
robot:
  urdf: ../../assets/robots/panda.urdf
  limits: ../../assets/robots/panda_limits.yaml
  base: {xyz: [0.1, 0, 0], rpy: [0, 0, 0.5]}
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
  tool: {parent: panda_link8, xyz: [0, 0, 0.2], rpy: [0, 0, 0]}
world:
  ground: false
  obstacles:
    - {name: pallet, box: [1.2, 0.8, 0.144], pose: {xyz: [0.6, 0, 0.072]}}
    - {name: pole, cylinder: {radius: 0.03, length: 1.0}, pose: {xyz: [0.45, 0.3, 0.5]}}
    - {name: ball, sphere: 0.08, pose: {xyz: [0.4, -0.2, 0.6], rpy: [0.1, 0.2, 0.3]}}
    - {name: scan, octomap: maps/shelf.bt}
map:
  voxel_size: 0.01
  bounds: {min: [-0.5, -0.5, 0.0], max: [0.5, 0.5, 1.0]}
  robot_base_as_obstacle: false
  max_voxels: 2000000
task:
  goal: {xyz: [0.5, -0.3, 0.25], rpy: [3.14159, 0, 0]}
  via: [[0.3, 0.35, 0.55], [0.4, 0.1, 0.5]]
  approach: {direction: [0, 0, -2], distance: 0.05}
  tolerance: {position: 0.002, orientation: 0.03}
  timeout: 12.5
sim:
  dt: 0.0005
  gravity: [0, 0, -9.80665]
  abort_on_limit_violation: false
  stop_on_contact: false
pipeline:
  planner:    {plugin: straight_line, params: {}}
  trajectory: {plugin: polyline}
  guidance:   {plugin: pursuit, params: {speed: 0.25, lookahead: 3e-2}}
  controller:
    plugin: dls
    params:
      damping: 0.01
      clamp: true
      mode: fast
      quoted: "0.5"
      gains: [1, 2.5, -3]
variants:
  no_joint_term: {pipeline: {controller: {params: {damping: 0}}}}
  slow:
    sim: {dt: 0.002}
    task: {tolerance: {position: 0.01}}
    world: {obstacles: [{name: only, sphere: 0.1}]}
