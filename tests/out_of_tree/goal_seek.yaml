# The default task flown with the out-of-tree guidance plugin `goal_seek`
# (tests/out_of_tree/project): run by the out-of-tree test with the installed
# vsnet and --plugin-path pointing at the project's plugin folder.
name: out_of_tree_goal_seek
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
task:
  goal: {xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}
  approach: {direction: [0, 0, -1], distance: 0.10}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 20
pipeline:
  planner: {plugin: straight_line}
  trajectory: {plugin: polyline}
  guidance: {plugin: goal_seek, params: {v_max: 0.1}}
  controller: {plugin: dls}
