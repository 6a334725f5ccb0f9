# expect: {file}:4:9: robot.urdf: {dir}/robots/radius_inf.urdf: not a valid URDF: radius [inf] is not a valid float; Could not parse collision element for Link [arm]
name: bad
robot:
  urdf: robots/radius_inf.urdf
  initial_q: [0]
  tool: {parent: arm}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
