# expect: {file}:9:3: sim.dt: expected each key once, got it again (first at line 8)
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
sim:
  dt: 0.001
  dt: 0.002
