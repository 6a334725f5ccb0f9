# expect: {file}:5:5: expected valid YAML, got a syntax error: end of sequence flow not found
name: bad
robot:
  initial_q: [0, 1, 2
task:
  goal: {}
