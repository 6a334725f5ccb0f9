joints:
  panda_joint1: {velocity: 2.175, lower: -2.8973, upper: soft}
