# expect: {file}:4:9: robot.urdf: {dir}/robots/origin_nan.urdf: not a valid URDF: Unable to parse component [nan] to a double (while parsing a vector value); Could not parse collision element for Link [arm]
name: bad
robot:
  urdf: robots/origin_nan.urdf
  initial_q: [0]
  tool: {parent: arm}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
