# Example A of Belkhouche & Belkhouche (2004), Fig. 3: a target on a horizontal line.
# The robot starts on the line of sight (λ0 = π/2), so no heading regulation.
# Exact pure pursuit catches it at T = r0·v_r/(v_r² − v_b²) = 1.2 s at (3.4, 10).
description: "Paper example A: target at 2 m/s on y = 10, robot at 8 m/s from (1, 1)"
field: arena
duration: 3.0
capture_radius: 0.01
control_rate: 240
physics_rate: 240
robot: {pose: [1.0, 1.0, 1.5707963267948966], speed: 8.0}
target:
  kind: scripted
  motion: line
  position: [1.0, 10.0]
  speed: 2.0
  heading: 0.0
controller: pure_pursuit
