# expect: {file}:8:15: map.voxel_size: expected a grid whose diagonal fits the distance transform (about 26 000 voxels), got 80000 x 1 x 1
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
map:
  voxel_size: 0.001
  bounds: {min: [-40, 0, 0], max: [40, 0.001, 0.001]}
