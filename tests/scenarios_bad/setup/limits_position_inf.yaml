# expect: {file}:5:11: robot.limits: {dir}/limits/position_inf.yaml:3: joints.panda_joint2.lower: expected a finite number
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
  limits: limits/position_inf.yaml
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
