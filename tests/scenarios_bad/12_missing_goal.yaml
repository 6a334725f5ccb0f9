# expect: {file}:6:3: task: expected exactly one of goal, goal_q, got none
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  timeout: 10
