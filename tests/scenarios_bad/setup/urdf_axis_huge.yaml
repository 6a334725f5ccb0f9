# expect: {file}:4:9: robot.urdf: {dir}/robots/axis_huge.urdf: joint 'j1' <axis>: axis must be finite with a finite length
name: bad
robot:
  urdf: robots/axis_huge.urdf
  initial_q: [0]
  tool: {parent: arm}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
