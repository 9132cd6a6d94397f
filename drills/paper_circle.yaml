# Example B of Belkhouche & Belkhouche (2004), Fig. 5: a target turning at constant ω_b.
# The paper gives only the start points, t_f = 1.18 s and the point (1.63, 11.9).
# We keep the speeds of example A (v_b = 2 m/s, v_r = 8 m/s) and choose ω_b and θ_b0
# so that the target passes the paper's interception point at the paper's time:
# ω_b = 0.3588 rad/s, θ_b0 = 1.9838 rad (113.7°). Exact pursuit then catches it at
# 1.06 s; see docs/paper.md for why the paper's times are ~10 % longer.
description: "Paper example B: target at 2 m/s turning at 0.3588 rad/s, robot at 8 m/s"
field: arena
duration: 3.0
capture_radius: 0.01
control_rate: 240
physics_rate: 240
robot: {pose: [10.0, 10.0, 3.141592653589793], speed: 8.0}
target:
  kind: scripted
  motion: circle
  position: [3.0, 10.0]
  speed: 2.0
  heading: 1.9838
  turn_rate: 0.3588
controller: pure_pursuit
