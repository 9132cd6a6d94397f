# Two entrants, matches only: the --sprt test (default_ai far stronger than idle).
entrants:
  ai: default_ai
  idle: idle
events:
  matches:
    - {field: vss, team_size: 1, duration: 5, pairs: 60}
