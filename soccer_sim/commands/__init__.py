"""Subcommands of ``soccer-sim`` (one module each, listed in ``soccer_sim.cli``)."""
