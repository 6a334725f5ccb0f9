# expect: {file}:9:35: world.obstacles[0].sphere: expected exactly one of box, cylinder, sphere, capsule, octomap, got box and sphere
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
world:
  obstacles:
    - {name: odd, box: [1, 1, 1], sphere: 0.5}
