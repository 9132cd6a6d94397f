# A quick tournament (a few seconds on 2 cores): three pursuit variants on two
# bundled drills and a random drill family (K = 8 seeds), then in short 2 v 2
# matches against each other (drills need robot controllers, so the entrants
# are robot controllers: each robot of a team chases the ball with the law).
# Used by the tests and the README.
description: "Quick: pursuit variants on drills and in short 2 v 2 matches"
entrants:
  pursuit: pure_pursuit
  regulation: heading_regulation
  soft_gain: pure_pursuit[gain=3]
format: round_robin
events:
  drills:
    - drill: paper_line
      seeds: 1
    - drill: ball_fast
      seeds: 1
    - family:
        field: arena
        target: scripted
        distance: [2.0, 6.0]
        target_speed: [0.5, 3.0]
        motions: [line, circle, random]
        turn_rate: [0.2, 1.5]
        obstacles: [0, 0]
        duration: 6.0
      seeds: 8
  matches:
    - field: vss
      team_size: 2
      duration: 8.0
      pairs: 2
act_timeout: 0.05                  # s of CPU time per act
