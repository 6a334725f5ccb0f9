# expect: {file}:5:15: robot.base.xyz: expected 3 numbers, got 2
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
  base: {xyz: [0, 0]}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
