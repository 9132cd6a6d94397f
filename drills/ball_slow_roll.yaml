# A slowly rolling ball on the arena; the robot starts facing away from it, so
# the heading-regulation arc turns it onto the line of sight first.
description: "Arena: a ball rolling at 1 m/s, robot at 3 m/s starting 120° off the LOS"
field: arena
duration: 10.0
capture_radius: 0.01
control_rate: 120
physics_rate: 240
robot: {pose: [0.0, 0.0, -1.5], speed: 3.0}
target:
  kind: ball
  position: [4.0, 3.0]
  velocity: [0.0, 1.0]
controller: heading_regulation
controller_params: {turn_rate: 6.0}
