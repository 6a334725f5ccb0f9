# expect: --set sim.dtt=0.1: sim.dtt: expected one of dt, gravity, abort_on_limit_violation, stop_on_contact, got unknown key "dtt"
# set: sim.dtt=0.1
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
