# panda_joint4's position rows crossed: lower above upper
joints:
  panda_joint4: {lower: 0.0175, upper: -3.0718}
