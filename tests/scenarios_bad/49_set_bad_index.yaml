# expect: --set tasks.3.timeout=5: tasks[3]: expected an index below 1, got 3
# set: tasks.3.timeout=5
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
tasks:
  - goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
