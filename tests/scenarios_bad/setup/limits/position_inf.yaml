joints:
  panda_joint2:
    lower: -.inf
