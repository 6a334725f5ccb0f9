# expect: {file}:5:11: robot.limits: {dir}/limits/scalar.yaml:1: expected a mapping with key 'joints'
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
  limits: limits/scalar.yaml
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
