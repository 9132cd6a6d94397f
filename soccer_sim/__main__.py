"""``python -m soccer_sim`` is the ``soccer-sim`` command."""

from .cli import main

raise SystemExit(main())
