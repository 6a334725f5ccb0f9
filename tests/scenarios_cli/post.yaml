name: post
description: a post where the hand passes when joint 1 sweeps through 0 at the ready pose (for vsnet check)
robot:
  initial_q: [-1.0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  obstacles:
    - {name: post, box: [0.04, 0.04, 0.04], pose: {xyz: [0.307, 0, 0.50]}}
task:
  goal: {xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}
