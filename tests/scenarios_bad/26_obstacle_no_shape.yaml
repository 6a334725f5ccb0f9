# expect: {file}:9:7: world.obstacles[0]: expected exactly one of box, cylinder, sphere, capsule, octomap, got none
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
world:
  obstacles:
    - {name: nothing, pose: {xyz: [0, 0, 1]}}
