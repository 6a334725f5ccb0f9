# a lone upper row below the URDF's lower limit of panda_joint6 (-0.0175)
joints:
  panda_joint6: {upper: -0.5}
