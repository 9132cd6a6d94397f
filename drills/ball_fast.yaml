# A ball faster than the robot: kicked at 3.5 m/s, it outruns a robot limited to
# 2 m/s until rolling friction (μ = 0.03, 0.29 m/s²) slows it below 2 m/s
# (after about 5 s); the robot catches it some seconds later.
description: "Arena: ball at 3.5 m/s vs. a 2 m/s robot; caught once friction slows it"
field: arena
duration: 20.0
capture_radius: 0.01
control_rate: 60
physics_rate: 240
robot: {pose: [-7.0, 9.0, 0.0], speed: 2.0, max_speed: 2.0}
target:
  kind: ball
  position: [-5.0, 10.0]
  velocity: [3.5, 0.0]
controller: pure_pursuit
