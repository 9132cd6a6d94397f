"""Is there a display? Asked of the server itself, so an unreachable DISPLAY means
headless (with a warning), never an off-screen window waiting for a key."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from soccer_sim.render.display import _x11_answers, display_available, display_warning

X11_DIR = Path("/tmp/.X11-unix")


def _free_display_number() -> int:
    return next(n for n in range(180, 400) if not (X11_DIR / f"X{n}").exists())


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="X11 sockets")
def test_a_display_that_does_not_answer_is_no_display(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SDL_VIDEODRIVER", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    number = _free_display_number()
    monkeypatch.setenv("DISPLAY", f":{number}")
    assert not display_available()
    assert display_warning() == f"display ':{number}' does not answer: running headless"
    monkeypatch.setenv("DISPLAY", "")
    assert not display_available() and display_warning() is None


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="X11 sockets")
def test_a_listening_x_socket_is_a_display(monkeypatch: pytest.MonkeyPatch) -> None:
    number = _free_display_number()
    X11_DIR.mkdir(exist_ok=True)
    path = X11_DIR / f"X{number}"
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as server:
        server.bind(str(path))
        server.listen(16)  # never accepted: each probe sits in the backlog
        try:
            assert _x11_answers(f":{number}") and _x11_answers(f":{number}.0")
            monkeypatch.delenv("SDL_VIDEODRIVER", raising=False)
            monkeypatch.setenv("DISPLAY", f":{number}")
            assert display_available() and display_warning() is None
            monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
            assert not display_available()
        finally:
            path.unlink()
    assert not _x11_answers(f":{number}")


def test_garbled_displays_are_no_display() -> None:
    for display in ("", "nonsense", ":x", "host:", ":1.a.b"):
        assert not _x11_answers(display), display


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="X11 sockets")
def test_drill_with_an_unreachable_display_runs_headless() -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("SDL_VIDEODRIVER",
                                                           "WAYLAND_DISPLAY")}
    env["DISPLAY"] = f":{_free_display_number()}"
    result = subprocess.run([sys.executable, "-m", "soccer_sim", "drill", "paper_line"],
                            capture_output=True, text=True, timeout=60, env=env)
    assert result.returncode == 0, result.stderr
    assert "intercepted" in result.stdout
