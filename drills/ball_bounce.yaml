# A kicked ball that bounces off the top wall of a VSS field; the robot pursues
# the real ball (pymunk body, rolling friction, restitution) and must touch it.
description: "VSS: a ball kicked at the top wall, caught after its bounce"
field: vss
duration: 4.0
capture_radius: 0.005
control_rate: 120
physics_rate: 240
robot: {pose: [-0.45, -0.3, 0.5], speed: 1.0}
target:
  kind: ball
  position: [0.0, 0.2]
  velocity: [0.6, 1.4]
controller: pure_pursuit
