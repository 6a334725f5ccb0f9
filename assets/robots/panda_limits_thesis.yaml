# The thesis's Table 1.1 (section 1.4.1.3) velocity [rad/s], acceleration [rad/s^2] and
# jerk [rad/s^3] limits, for its chapter-5 runs as it ran them (the scenarios' `thesis`
# variants select this file with robot.limits). Velocity: its "soft" row (equal to today's
# FCI figures); acceleration: its row 16.5 ... 22 (today's FCI: 15 ... 20); jerk: its second
# "qddot_max" row, 50000 for every joint (the jerk row, mislabelled; today's FCI: 3750 ...
# 10000). Older Franka documentation, not the limits a Panda enforces today: the default
# panda_limits.yaml keeps the current FCI figures.
# Not here: Table 1.1's position rows. This file format carries velocity, acceleration and
# jerk only; the joint positions stay the URDF's (FCI), so joint 4's upper limit is -0.0698
# (Table 1.1's soft row: 0.0175, its hard row 0.0873) and joint 6's lower -0.0175 as in both.
joints:
  panda_joint1: {velocity: 2.1750, acceleration: 16.5, jerk: 50000.0}
  panda_joint2: {velocity: 2.1750, acceleration: 8.25, jerk: 50000.0}
  panda_joint3: {velocity: 2.1750, acceleration: 13.75, jerk: 50000.0}
  panda_joint4: {velocity: 2.1750, acceleration: 13.75, jerk: 50000.0}
  panda_joint5: {velocity: 2.6100, acceleration: 16.5, jerk: 50000.0}
  panda_joint6: {velocity: 2.6100, acceleration: 22.0, jerk: 50000.0}
  panda_joint7: {velocity: 2.6100, acceleration: 22.0, jerk: 50000.0}
