# expect: {file}:7:29: world.obstacles[0].octomap: {dir}/maps/too_deep.bt: not a valid binary OctoMap (.bt) file: the tree is deeper than 16 levels
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
world:
  obstacles:
    - {name: scan, octomap: maps/too_deep.bt}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
