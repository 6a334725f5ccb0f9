# expect: {file}:8:24: pipeline.controller.plugin: expected a plugin name (found on the plugin path), got a path "libdls.so"
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
pipeline:
  controller: {plugin: libdls.so}
