# expect: {file}:8:38: map.bounds.max[1]: expected more than map.bounds.min[1] = 1, got 0.5
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
map:
  bounds: {min: [-1, 1, 0], max: [1, 0.5, 1]}
