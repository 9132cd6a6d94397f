"""The environments' tests need the rl extra (in the test extra, so CI has it)."""

from __future__ import annotations

import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")  # before pygame is imported
