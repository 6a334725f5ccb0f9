name: batch
description: the default task with speed variants and misbehaving controllers, for compare
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  obstacles:
    - {name: side_box, box: [0.2, 0.2, 0.3], pose: {xyz: [0.45, 0.35, 0.15]}}
task:
  goal: {xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}
  timeout: 20
# the thesis pipeline, named: the speed variants set the los guidance's v_max
pipeline: {planner: {plugin: edt_astar}, trajectory: {plugin: relaxed_bspline}, guidance: {plugin: los}, controller: {plugin: qp_soft}}
variants:
  fast: {pipeline: {guidance: {params: {v_max: 0.3}}}}
  slow: {pipeline: {guidance: {params: {v_max: 0.08}}}}
  crash: {pipeline: {controller: {plugin: crashing_controller}}}
  hang: {pipeline: {controller: {plugin: hanging_controller}}}
