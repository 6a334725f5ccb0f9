# expect: {file}:4:26: robot.initial_q[2]: expected a finite number, got .nan
name: bad
robot:
  initial_q: [0, -0.785, .nan, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
