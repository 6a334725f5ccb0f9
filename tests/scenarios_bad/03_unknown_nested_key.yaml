# expect: {file}:5:10: robot.tool.prent: expected one of parent, xyz, rpy, got unknown key "prent"
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
  tool: {prent: panda_link8}
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
