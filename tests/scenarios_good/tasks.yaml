# A list of tasks, done in order.
name: two_tasks
robot: {initial_q: [0, 0, 0, -1.5, 0, 1.5, 0]}
tasks:
  - goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
  - goal: {xyz: [0.4, 0.2, 0.3], rpy: [3.14159, 0, 0]}
    timeout: 5
