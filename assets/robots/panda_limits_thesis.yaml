# The thesis's Table 1.1 (section 1.4.1.3) joint limits, for its chapter-5 runs as it ran them
# (the scenarios' `thesis` variants select this file with robot.limits). Position [rad]: its
# "soft" rows q_min,soft / q_max,soft, which are the URDF's (FCI) limits except joint 4's upper,
# 0.0175 here against the URDF's -0.0698 (Table 1.1's hard row: 0.0873). Velocity [rad/s]: its
# "soft" row (equal to today's FCI figures); acceleration [rad/s^2]: its row 16.5 ... 22
# (today's FCI: 15 ... 20); jerk [rad/s^3]: its second "qddot_max" row, 50000 for every joint
# (the jerk row, mislabelled; today's FCI: 3750 ... 10000). Older Franka documentation, not the
# limits a Panda enforces today: the default panda_limits.yaml keeps the current FCI figures
# (and no position rows: the URDF's).
joints:
  panda_joint1: {lower: -2.8973, upper: 2.8973, velocity: 2.1750, acceleration: 16.5, jerk: 50000.0}
  panda_joint2: {lower: -1.7628, upper: 1.7628, velocity: 2.1750, acceleration: 8.25, jerk: 50000.0}
  panda_joint3: {lower: -2.8973, upper: 2.8973, velocity: 2.1750, acceleration: 13.75, jerk: 50000.0}
  panda_joint4: {lower: -3.0718, upper: 0.0175, velocity: 2.1750, acceleration: 13.75, jerk: 50000.0}
  panda_joint5: {lower: -2.8973, upper: 2.8973, velocity: 2.6100, acceleration: 16.5, jerk: 50000.0}
  panda_joint6: {lower: -0.0175, upper: 3.7525, velocity: 2.6100, acceleration: 22.0, jerk: 50000.0}
  panda_joint7: {lower: -2.8973, upper: 2.8973, velocity: 2.6100, acceleration: 22.0, jerk: 50000.0}
