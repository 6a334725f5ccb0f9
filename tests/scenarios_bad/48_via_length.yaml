# expect: {file}:7:28: task.via[1]: expected 3 numbers, got 2
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
  via: [[0.3, 0.35, 0.55], [0.3, 0.35]]
