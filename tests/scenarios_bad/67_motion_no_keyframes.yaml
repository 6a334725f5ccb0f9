# expect: {file}:11:27: world.obstacles[0].motion.keyframes: expected at least one keyframe {t, xyz, rpy}, got none
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
world:
  obstacles:
    - name: hand
      sphere: 0.05
      motion: {keyframes: []}
