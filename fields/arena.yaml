# The paper's open plane: a walled square spanning -10 .. 30 m on both axes, so the
# coordinates of Belkhouche & Belkhouche (2004) are used unchanged. The robot limits
# are generous (the paper's robot is kinematic): 10 m/s, 40 rad/s and a grip high
# enough for an 8 m/s robot to turn at 30 rad/s.
name: arena
description: The paper's plane, -10..30 m on both axes, no goals
length: 40.0
width: 40.0
center: [10.0, 10.0]
wall: {restitution: 0.7, friction: 0.2}
ball:
  radius: 0.11           # size-5 football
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
  wheel_grip: 40.0       # idealised: the paper's robot never skids
