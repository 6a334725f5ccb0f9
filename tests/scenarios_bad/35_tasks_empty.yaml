# expect: {file}:5:8: tasks: expected a non-empty list of tasks, got an empty list
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
tasks: []
