# expect: {file}:4:9: robot.urdf: {dir}/robots/joint_cycle.urdf: link 'a' is not connected to the root link 'base' (a joint cycle, or a second tree)
name: bad
robot:
  urdf: robots/joint_cycle.urdf
  initial_q: [0]
  tool: {parent: arm}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
