# expect: {file}:4:9: robot.urdf: {dir}/robots/velocity_negative.urdf: joint 'j1' <limit>: velocity must be a positive finite number [rad/s or m/s], got -2
name: bad
robot:
  urdf: robots/velocity_negative.urdf
  initial_q: [0]
  tool: {parent: arm}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
