# expect: {file}:11:15: world.obstacles[0].motion: expected no motion on an octomap obstacle (only primitives move), got 1 keyframe
name: bad
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
world:
  obstacles:
    - name: scan
      octomap: ../scenarios_good/maps/shelf.bt
      motion: {keyframes: [{t: 1, xyz: [0, 0, 1]}]}
