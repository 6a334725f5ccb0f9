# expect: {file}:8:3: variants.base: expected a name other than base (the unmodified scenario), got base
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
variants:
  base: {sim: {dt: 0.002}}
