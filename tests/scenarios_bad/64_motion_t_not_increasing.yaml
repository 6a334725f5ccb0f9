# expect: {file}:11:58: world.obstacles[0].motion.keyframes[1].t: expected more than keyframes[0].t = 1 (strictly increasing), got 1
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
world:
  obstacles:
    - name: hand
      sphere: 0.05
      motion: {keyframes: [{t: 1.0, xyz: [0, 0, 1]}, {t: 1.0, xyz: [0, 0, 1]}]}
