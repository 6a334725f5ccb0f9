name: path_blocked_for_good
description: >
  The default task with the default (whole-arm) pipeline while a box (10 cm)
  is lowered onto the arm's path as it sets off and left there for good.
  Base: the net sees its joint path blocked at the first camera frames that
  show the box, replans around it from where the arm is (twice, as the box
  comes down) and reaches the goal without contact. Variant no_replan: the
  arm keeps its first plan, the dampers hold it off the box, and the task
  times out.
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  ground: true
  obstacles:
    - {name: side_box, box: [0.2, 0.2, 0.3], pose: {xyz: [0.45, 0.35, 0.15]}}
    - name: box_put_down
      box: [0.10, 0.10, 0.10]
      pose: {xyz: [0.35, -0.2, 1.2]}
      motion:
        keyframes:
          - {t: 0.2, xyz: [0.35, -0.2, 0.5]}
task:
  goal: {xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}
  approach: {direction: [0, 0, -1], distance: 0.10}
  tolerance: {position: 0.001, orientation: 0.02}
  timeout: 12
sim:
  stop_on_contact: false
variants:
  no_replan: {replan: {when_blocked: false}}
