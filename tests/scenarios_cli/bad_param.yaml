name: bad-param
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
task:
  goal: {xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}
pipeline:
  controller:
    plugin: dls
    params: {no_such_param: 1}
