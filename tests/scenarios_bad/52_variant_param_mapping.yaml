# expect: {file}:10:40: variants.v1.pipeline.controller.params: expected a mapping of parameters, got 5
# variant: v1
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
variants:
  slow: {sim: {dt: 0.002}}
  v1: {pipeline: {controller: {params: 5}}}
