# expect: {file}:7:30: task.via[1][1]: expected a value within +-100 [m], got -2e+05
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
  via: [[0.4, 0, 0.5], [0.4, -2e5, 0.5]]
