# expect: {file}:7:29: world.obstacles[0].octomap: {dir}/maps/all_free.bt: not a valid binary OctoMap (.bt) file: no occupied voxel (the obstacle would be empty)
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
world:
  obstacles:
    - {name: scan, octomap: maps/all_free.bt}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
