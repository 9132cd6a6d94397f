# The default AI against teams of ball chasers (issue #8's strength test): every robot
# of a chaser team runs the law on the ball. A gauntlet: default_ai plays each chaser
# team in 25 game pairs (same seed, sides swapped) of 60 s on vss 3 v 3.
#   soccer-sim tournament ai_vs_chasers
description: "default_ai against pure_pursuit and predictive_intercept chasers, vss 3 v 3"
entrants:
  default_ai: default_ai
  pure_pursuit_chasers: pure_pursuit
  predictive_chasers: predictive_intercept
format: gauntlet
gauntlet: default_ai
events:
  matches:
    - field: vss
      team_size: 3
      duration: 60.0               # s of match time
      pairs: 25
act_timeout: 0.05                  # s of CPU time per act
