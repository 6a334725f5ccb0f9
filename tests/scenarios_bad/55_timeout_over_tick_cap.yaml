# expect: {file}:7:12: task.timeout: expected at most 5000000 simulated ticks over all tasks (timeout / sim.dt = 1e+10 at dt 0.001 s), got 1e+07 s
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
  timeout: 1e7
