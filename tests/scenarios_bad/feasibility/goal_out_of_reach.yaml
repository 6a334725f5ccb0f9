# expect: {file}:7:9: task.goal: expected a tool pose within the arm's reach, got (1.2, 0, 0.6) with this orientation: no inverse kinematics solution within the joint limits
# A goal 1.2 m from the shoulder: beyond the Panda's 0.855 m reach.
name: goal-out-of-reach
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
task:
  goal: {xyz: [1.2, 0.0, 0.6], rpy: [3.14159265, 0, 0]}
  timeout: 5
