# A Fig. 7-like scene: example A's target and robot, with obstacles between them
# (the paper gives no coordinates for Fig. 7). The robot switches to the
# obstacle-avoidance mode when its look-ahead step (eq. 24) falls in a full or
# mixed cell of the decomposition, and back to tracking mode once it is clear.
description: "Pursuit among obstacles (Fig. 7-like): example A with four obstacles"
field: arena
duration: 4.0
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
obstacles:
  - {center: [1.1, 4.0], radius: 0.6}
  - {center: [2.6, 6.6], radius: 0.5}
  - {center: [0.2, 7.2], radius: 0.5}
  - {center: [3.0, 8.9], radius: 0.35}
controller: pursuit_avoid
controller_params: {cell_size: 0.2, lookahead: 0.15}
