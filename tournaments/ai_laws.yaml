# The default AI with each interception law, in 3 v 3 matches on the VSS field:
# every pair of laws plays 5 game pairs (same seed, sides swapped).
#   soccer-sim tournament ai_laws
description: "default_ai with each interception law, round robin in 3 v 3 matches"
entrants:
  pure_pursuit: default_ai[law=pure_pursuit]
  proportional_navigation: default_ai[law=proportional_navigation]
  augmented_pn: default_ai[law=augmented_pn]
  deviated_pursuit: default_ai[law=deviated_pursuit]
  constant_bearing: default_ai[law=constant_bearing]
  predictive_intercept: default_ai[law=predictive_intercept]
format: round_robin
events:
  matches:
    - field: vss
      team_size: 3
      duration: 60.0               # s of match time
      pairs: 5
act_timeout: 0.05                  # s of CPU time per act
