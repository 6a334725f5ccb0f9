# expect: {file}:9:29: world.obstacles[0].octomap: expected an existing file, got "maps/missing.bt" (no such file: {dir}/maps/missing.bt)
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
world:
  obstacles:
    - {name: scan, octomap: maps/missing.bt}
