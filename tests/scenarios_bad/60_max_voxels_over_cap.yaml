# expect: {file}:10:15: map.max_voxels: expected at most 2000000000, got 5000000000
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
map:
  voxel_size: 0.01
  bounds: {min: [0, 0, 0], max: [655.36, 655.37, 0.01]}
  max_voxels: 5e9
