# expect: {file}:9:11: tasks[1].goal: expected a tool pose within the arm's reach, got (-0.3, 0, -0.6) with this orientation: no inverse kinematics solution within the joint limits
# The first task is fine; the second's goal is behind the robot, under the floor.
name: second-task-out-of-reach
robot:
  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
tasks:
  - goal: {xyz: [0.5, -0.3, 0.35], rpy: [3.14159265, 0, 0]}
    timeout: 5
  - goal: {xyz: [-0.3, 0.0, -0.6], rpy: [3.14159265, 0, 0]}
    timeout: 5
