# expect: {file}:6:16: task.goal.xyz[0]: expected a value within +-100 [m], got 1e+300
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [1e300, 0, 0.4], rpy: [3.14159, 0, 0]}
