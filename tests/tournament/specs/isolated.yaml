# isolation: process; a native hang forfeits by the act budget, the others play.
entrants:
  ai: default_ai
  pursuit: pure_pursuit
  native: bots.py:NativeHanger
format: gauntlet
gauntlet: ai
isolation: process
act_timeout: 0.05
events:
  matches:
    - {field: vss, team_size: 2, duration: 3, pairs: 1}
