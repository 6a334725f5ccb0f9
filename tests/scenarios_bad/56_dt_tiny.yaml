# expect: {file}:8:7: sim.dt: expected a step within [1e-05, 1] s, got 1e-300
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
sim:
  dt: 1e-300
