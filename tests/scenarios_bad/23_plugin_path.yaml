# expect: {file}:9:13: pipeline.planner.plugin: expected a plugin name (found on the plugin path), got a path "./build/plugins/straight_line"
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
pipeline:
  planner:
    plugin: ./build/plugins/straight_line
