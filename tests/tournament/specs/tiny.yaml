# Small and fast: for the dask and isolation tests.
entrants:
  pursuit: pure_pursuit
  soft: pure_pursuit[gain=3]
events:
  drills:
    - family: {field: arena, distance: [2, 5], motions: [line, circle], duration: 4}
      seeds: 4
  matches:
    - {field: vss, team_size: 2, duration: 4, pairs: 2}
