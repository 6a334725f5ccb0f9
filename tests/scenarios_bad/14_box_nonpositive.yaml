# expect: {file}:9:32: world.obstacles[0].box[1]: expected a positive number [m], got 0
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
world:
  obstacles:
    - {name: crate, box: [0.2, 0, 0.3]}
