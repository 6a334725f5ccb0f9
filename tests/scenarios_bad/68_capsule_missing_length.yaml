# expect: {file}:10:16: world.obstacles[0].capsule.length: expected a length [m] (required), got nothing
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
world:
  obstacles:
    - name: hand
      capsule: {radius: 0.05}
