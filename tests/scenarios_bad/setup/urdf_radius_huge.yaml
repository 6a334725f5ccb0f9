# expect: {file}:4:9: robot.urdf: {dir}/robots/radius_huge.urdf: link 'arm' <collision>: cylinder size must be in (0, 100] m
name: bad
robot:
  urdf: robots/radius_huge.urdf
  initial_q: [0]
  tool: {parent: arm}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
