# expect: {file}:7:29: world.obstacles[0].octomap: {dir}/maps/truncated.bt: not a valid binary OctoMap (.bt) file: the tree data ends early (truncated at byte 244)
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
world:
  obstacles:
    - {name: scan, octomap: maps/truncated.bt}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
