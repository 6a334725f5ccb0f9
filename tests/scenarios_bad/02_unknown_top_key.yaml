# expect: {file}:7:1: simulation: expected one of name, description, robot, world, perception, ssm, replan, map, task, tasks, sim, pipeline, variants, got unknown key "simulation"
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
simulation: {dt: 0.001}
