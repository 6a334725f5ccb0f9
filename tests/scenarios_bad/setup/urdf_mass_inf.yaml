# expect: {file}:4:9: robot.urdf: {dir}/robots/mass_inf.urdf: not a valid URDF: Inertial: mass [inf] is not a float; Could not parse inertial element for Link [arm]
name: bad
robot:
  urdf: robots/mass_inf.urdf
  initial_q: [0]
  tool: {parent: arm}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
