# expect: {file}:10:14: pipeline.controller.params.gains: expected a number, true/false, a string or a list of numbers, got a mapping
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
pipeline:
  controller:
    params:
      gains: {kp: 1}
