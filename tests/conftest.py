"""Tests run headless: pygame draws off-screen (also when run without CI's environment)."""

import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
