# expect: --set sim.dt=fast: sim.dt: expected a positive number [s], got "fast"
# set: pipeline.controller.params.mu=fast
# set: sim.dt=fast
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
