# expect: {file}:4:9: robot.urdf: {dir}/robots/two_parents.urdf: link 'arm' is reached twice from the root (two parents, or a joint cycle)
name: bad
robot:
  urdf: robots/two_parents.urdf
  initial_q: [0]
  tool: {parent: arm}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
