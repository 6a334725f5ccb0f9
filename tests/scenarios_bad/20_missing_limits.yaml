# expect: {file}:5:11: robot.limits: expected an existing file, got "no_limits.yaml" (no such file: {dir}/no_limits.yaml)
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
  limits: no_limits.yaml
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
