# expect: {file}:11:5: variants: expected variants only at the top level of the file, got them inside an override
# variant: nested
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
variants:
  nested:
    sim: {dt: 0.002}
    variants: {deeper: {sim: {dt: 0.003}}}
