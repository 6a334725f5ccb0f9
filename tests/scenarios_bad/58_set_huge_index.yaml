# expect: --set robot.initial_q.99999999999999999999=1: robot.initial_q[99999999999999999999]: expected an index below 7, got 99999999999999999999
# set: robot.initial_q.99999999999999999999=1
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
