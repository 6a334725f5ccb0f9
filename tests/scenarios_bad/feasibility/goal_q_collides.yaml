# expect: {file}:10:11: task.goal_q: expected a goal configuration free of contact, got panda_hand / post penetrating 44.3 mm, panda_link7 / post penetrating 44.3 mm, panda_link5 / post penetrating 35.2 mm and 1 more
# A joint-space goal whose configuration puts the arm in a post.
name: goal-q-collides
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  obstacles:
    - {name: post, cylinder: {radius: 0.1, length: 1.2}, pose: {xyz: [0.35, 0.35, 0.6]}}
task:
  goal_q: [0.785398, 0.2, 0, -2.0, 0, 2.2, 0.785398]
  timeout: 5
