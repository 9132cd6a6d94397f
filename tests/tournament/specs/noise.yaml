# A drill family that sweeps imperfect sensing (the same family without it beside it).
entrants:
  pursuit: pure_pursuit
  pn: proportional_navigation
events:
  drills:
    - family: {field: arena, distance: [3, 5], motions: [line], duration: 6}
      seeds: 6
    - family:
        field: arena
        distance: [3, 5]
        motions: [line]
        duration: 6
        sensing: {position_noise: [0.02, 0.2], heading_noise: [0.0, 0.1], latency_ticks: [2, 8],
                  drop_probability: [0.0, 0.3]}
      seeds: 6
