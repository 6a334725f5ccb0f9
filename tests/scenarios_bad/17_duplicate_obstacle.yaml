# expect: {file}:11:14: world.obstacles[2].name: expected a unique obstacle name, got "ball" again (first at line 9)
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
world:
  obstacles:
    - {name: ball, sphere: 0.1}
    - {name: box, box: [1, 1, 1]}
    - {name: ball, sphere: 0.2}
