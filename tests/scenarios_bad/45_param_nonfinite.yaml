# expect: {file}:9:21: pipeline.guidance.params.speed: expected a finite number, got .inf
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
pipeline:
  guidance:
    params: {speed: .inf}
