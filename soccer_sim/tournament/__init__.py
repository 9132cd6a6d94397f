"""Headless tournaments between controller variants (``soccer-sim tournament SPEC``).

One module per job: :mod:`.spec` (the YAML spec and its digest), :mod:`.families`
(random drill families), :mod:`.schedule` (games, ids and seeds), :mod:`.play`
(one game in a worker), :mod:`.isolation` (a controller in its own process),
:mod:`.executors` (local process pool, dask), :mod:`.store` (the results file),
:mod:`.stats` and :mod:`.standings` (intervals, Bradley–Terry, SPRT),
:mod:`.report` (table, Markdown, CSV, plot) and :mod:`.runner` (all of it).
See ``docs/tournaments.md``.
"""

from .runner import RunOptions, RunReport, run_tournament
from .schedule import Game, games
from .spec import Tournament, TournamentSpec, load_tournament

__all__ = ["Game", "RunOptions", "RunReport", "Tournament", "TournamentSpec", "games",
           "load_tournament", "run_tournament"]
