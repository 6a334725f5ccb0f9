# expect: {file}:4:14: robot.initial_q: expected a list of joint positions [rad], got an empty list
name: bad
robot:
  initial_q: []
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
