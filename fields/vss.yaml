# IEEE Very Small Size Soccer (VSS): 3 v 3, 7.5 cm cube robots, a golf ball.
name: vss
description: IEEE Very Small Size Soccer field, 1.50 x 1.30 m
length: 1.50
width: 1.30
corner_cut: 0.07
wall: {restitution: 0.6, friction: 0.3}
goal: {width: 0.40, depth: 0.10}
markings: {center_circle_radius: 0.20, goal_area: [0.15, 0.70]}
ball:
  radius: 0.02135        # 42.7 mm golf ball
  mass: 0.046
  rolling_friction: 0.05
  restitution: 0.8
  friction: 0.3
  max_speed: 6.0
robot:
  shape: box
  size: 0.075
  mass: 0.5
  max_speed: 1.5
  max_turn_rate: 20.0
  max_accel: 6.0
  max_angular_accel: 150.0
  wheel_grip: 1.0
# The IEEE VSS rules, simplified (see docs/rules.md): one 60 s "half" by default (a
# match's --duration), the stuck-ball free ball, and four fouls.
rules:
  halves: {count: 1, swap_sides: true}
  restarts:
    free_ball: {enabled: true}
    ball_out: false          # the field is walled: the ball never leaves it
    distance: 0.21           # m, opponents from the ball at a free or penalty kick
  fouls:
    defenders_in_area: {enabled: true, max_defenders: 1, time: 2.0}
    pushing_goalkeeper: {enabled: true, time: 1.0, speed: 0.05}
    robot_in_goal: {enabled: true, time: 0.5}
    holding: {enabled: true, time: 10.0, gap: 0.01}
