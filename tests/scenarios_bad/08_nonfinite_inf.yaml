# expect: {file}:8:19: sim.gravity[2]: expected a finite number, got -.inf
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
sim:
  gravity: [0, 0, -.inf]
