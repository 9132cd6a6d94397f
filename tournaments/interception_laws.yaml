# The six interception laws of controllers/ on the same random drill families and
# on the paper's drills: scripted targets that go straight, circle or weave, and
# rolling balls, every law on the same K seeds of each family.
#   soccer-sim tournament interception_laws
description: "Interception laws on drill families: success rate and intercept time"
entrants:
  pure_pursuit: pure_pursuit
  proportional_navigation: proportional_navigation
  augmented_pn: augmented_pn
  deviated_pursuit: deviated_pursuit
  constant_bearing: constant_bearing
  predictive_intercept: predictive_intercept
format: round_robin
events:
  drills:
    - drill: paper_line
    - drill: paper_circle
    - family:                      # a target on a straight line
        field: arena
        target: scripted
        distance: [2.0, 8.0]       # m
        target_speed: [0.5, 4.0]   # m/s
        motions: [line]
        duration: 10.0             # s
      seeds: 40
    - family:                      # a manoeuvring target: circles and random weaves
        field: arena
        target: scripted
        distance: [2.0, 8.0]
        target_speed: [0.5, 4.0]
        motions: [circle, random]
        turn_rate: [0.2, 1.5]      # rad/s
        duration: 10.0
      seeds: 40
    - family:                      # a kicked ball, rolling with friction
        field: arena
        target: ball
        distance: [1.0, 6.0]
        kick_speed: [0.5, 3.0]     # m/s
        duration: 10.0
      seeds: 30
    - family:                      # around obstacles
        field: arena
        target: scripted
        distance: [4.0, 8.0]
        target_speed: [0.5, 2.0]
        motions: [line, circle]
        obstacles: [1, 2]
        obstacle_radius: [0.3, 0.8]  # m
        duration: 12.0
      seeds: 20
act_timeout: 0.05                  # s of CPU time per act
