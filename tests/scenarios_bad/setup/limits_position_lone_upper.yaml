# expect: {file}:5:11: robot.limits: {dir}/limits/position_lone_upper.yaml:3: joints.panda_joint6: expected lower < upper, got lower -0.0175 and upper -0.5 rad (the other bound is the URDF's)
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
  limits: limits/position_lone_upper.yaml
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
