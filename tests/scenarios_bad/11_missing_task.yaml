# expect: {file}:2:1: task: expected a task {goal, ...} (required), got nothing
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
