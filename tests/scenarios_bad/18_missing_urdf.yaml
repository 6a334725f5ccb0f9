# expect: {file}:5:9: robot.urdf: expected an existing file, got "robots/nowhere.urdf" (no such file: {dir}/robots/nowhere.urdf)
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
  urdf: robots/nowhere.urdf
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
