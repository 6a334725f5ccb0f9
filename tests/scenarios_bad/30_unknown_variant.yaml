# expect: {file}:9:3: variants: expected a variant name (one of base, fast, slow), got "fastest"
# variant: fastest
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
variants:
  fast: {sim: {dt: 0.002}}
  slow: {sim: {dt: 0.0005}}
