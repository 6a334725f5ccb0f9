# expect: {file}:7:25: task.approach.direction: expected a non-zero vector, got [0, 0, 0]
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
  approach: {direction: [0, 0, 0]}
