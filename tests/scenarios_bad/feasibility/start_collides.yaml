# expect: {file}:6:14: robot.initial_q: expected a start configuration free of contact, got panda_link0 / pallet penetrating 100.0 mm, panda_link1 / pallet penetrating 160.0 mm (a run would end in a collision at its first tick)
# A pallet that overlaps the robot's base (the README's first example once
# did): a run ends in a collision at its first tick.
name: start-collides
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
world:
  obstacles:
    - {name: pallet, box: [1.2, 0.8, 0.144], pose: {xyz: [0.5, 0, 0.072]}}
task:
  goal: {xyz: [0.5, -0.3, 0.35], rpy: [3.14159265, 0, 0]}
  timeout: 5
