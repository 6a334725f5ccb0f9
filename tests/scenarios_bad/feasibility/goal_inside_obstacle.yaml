# expect: {file}:10:9: task.goal: expected a goal the arm can reach without contact, got (0.5, -0.3, 0.3): every one of 184 inverse kinematics solutions has a contact (the least deep: panda_link7 / crate penetrating 59.6 mm, panda_hand / crate penetrating 166.6 mm)
# The goal pose inside a box: every IK solution puts the hand in it.
name: goal-inside-obstacle
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  obstacles:
    - {name: crate, box: [0.3, 0.3, 0.3], pose: {xyz: [0.5, -0.3, 0.3]}}
task:
  goal: {xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}
  timeout: 5
