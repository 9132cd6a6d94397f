# isolation: process on drills: a failure keeps its file:line across the pipe, and a
# controller that kills its own process forfeits without touching the worker.
entrants:
  good: pure_pursuit
  raiser: bots.py:Raiser
  killer: bots.py:Killer
  nan: bots.py:NaNBot
isolation: process
events:
  drills:
    - drill: paper_line
