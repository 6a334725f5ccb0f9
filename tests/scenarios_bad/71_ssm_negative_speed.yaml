# expect: {file}:11:21: ssm.person_speed: expected a number >= 0 [m/s], got -1
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
world:
  obstacles:
    - name: hand
      sphere: 0.05
ssm: {person_speed: -1}
