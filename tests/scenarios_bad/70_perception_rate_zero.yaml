# expect: {file}:11:23: perception.rate_hz: expected a positive number [Hz], got 0
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
world:
  obstacles:
    - name: hand
      sphere: 0.05
perception: {rate_hz: 0}
