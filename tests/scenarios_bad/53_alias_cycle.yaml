# expect: {file}:8:15: pipeline.controller.params.inner: expected an alias to a node outside itself, got an alias cycle
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
pipeline:
  controller: &loop
    params: {inner: *loop}
