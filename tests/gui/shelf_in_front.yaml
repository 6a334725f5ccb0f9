name: shelf_in_front
description: >
  For the GUI's camera test (tests/unit/test_gui.cpp): a cabinet between the
  robot and the side the view usually looks from, and a long bench to its
  left; the default camera must frame both and see the arm past the cabinet.
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - {name: cabinet, box: [0.4, 0.4, 0.9], pose: {xyz: [0.75, -0.75, 0.45], rpy: [0, 0, -0.785398]}}
    - {name: bench, box: [1.6, 0.4, 0.45], pose: {xyz: [0.0, 0.85, 0.225]}}
task:
  goal: {xyz: [0.45, 0.25, 0.35], rpy: [3.14159265, 0, 0]}
  timeout: 10
