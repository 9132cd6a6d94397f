# The paper's plane with circular obstacles, for the obstacle-avoidance mode (Fig. 7).
name: arena_obstacles
description: The paper's plane with four circular obstacles
length: 40.0
width: 40.0
center: [10.0, 10.0]
wall: {restitution: 0.7, friction: 0.2}
ball:
  radius: 0.11
  mass: 0.43
  rolling_friction: 0.03
  restitution: 0.8
  friction: 0.3
  max_speed: 30.0
robot:
  shape: circle
  size: 0.4
  mass: 5.0
  max_speed: 10.0
  max_turn_rate: 40.0
  max_accel: 200.0
  max_angular_accel: 2000.0
  wheel_grip: 40.0
obstacles:
  - {center: [2.0, 4.0], radius: 0.6}
  - {center: [4.5, 6.5], radius: 0.8}
  - {center: [1.5, 7.5], radius: 0.5}
  - {center: [6.0, 3.0], radius: 0.7}
