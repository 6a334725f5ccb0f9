# expect: {file}:4:3: robot.initial_q: expected a list of joint positions [rad] (required), got nothing
name: bad
robot:
  base: {xyz: [0, 0, 0]}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
