# expect: {file}:8:53: pipeline.planner.params.time_limit: expected a number in [0.001, 1e+06] s, got 1e+10
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
pipeline:
  planner: {plugin: edt_astar, params: {time_limit: 1e10}}
