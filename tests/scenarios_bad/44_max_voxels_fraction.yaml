# expect: {file}:8:15: map.max_voxels: expected a whole number, got 1500000.5
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
map:
  max_voxels: 1500000.5
