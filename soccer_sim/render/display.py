"""Whether a window can be shown: the SDL driver and, on X11/Wayland systems, a display
server that answers.

No pygame here: asking costs a socket connect, not a pygame import, so a command can
decide between a window and a headless run before it imports anything that draws. A
``DISPLAY`` nobody answers on would make SDL fall back to an off-screen surface, where a
window would wait forever for a key: the server is asked first.
"""

from __future__ import annotations

import os
import socket
import sys


def display_available() -> bool:
    """True when a window could be shown: not the dummy/offscreen SDL driver and,
    on X11/Wayland systems, a display to connect to."""
    driver = os.environ.get("SDL_VIDEODRIVER", "").lower()
    if driver in ("dummy", "offscreen"):
        return False
    if sys.platform.startswith(("linux", "freebsd", "openbsd", "netbsd")):
        if driver in ("kmsdrm", "directfb"):
            return True
        # A DISPLAY nobody answers on makes SDL fall back to an off-screen surface,
        # where a window would wait forever for a key: ask the server first.
        return (_wayland_answers(os.environ.get("WAYLAND_DISPLAY", ""))
                or _x11_answers(os.environ.get("DISPLAY", "")))
    return True


def display_warning() -> str | None:
    """Why a display that was asked for (``DISPLAY`` / ``WAYLAND_DISPLAY`` set, no dummy
    driver) cannot be used, as one line for the user; None when there is nothing to say."""
    driver = os.environ.get("SDL_VIDEODRIVER", "").lower()
    named = os.environ.get("WAYLAND_DISPLAY") or os.environ.get("DISPLAY")
    if driver in ("dummy", "offscreen") or not named or display_available():
        return None
    return f"display {named!r} does not answer: running headless"


def _connects(family: int, address: str | tuple[str, int], timeout: float = 1.0) -> bool:
    try:
        with socket.socket(family, socket.SOCK_STREAM) as sock:
            sock.settimeout(timeout)
            sock.connect(address)
        return True
    except OSError:
        return False


def _x11_answers(display: str) -> bool:
    """True when the X server named by ``display`` (``:0``, ``host:1.0``) accepts a
    connection: its Unix socket, or TCP port 6000 + n on a remote host."""
    host, sep, rest = display.rpartition(":")
    if not sep:
        return False
    number = rest.split(".", 1)[0]
    if not number.isdigit():
        return False
    if host in ("", "unix") or host.startswith("/"):
        path = f"/tmp/.X11-unix/X{number}"
        if host.startswith("/"):  # launchd-style DISPLAY: the socket path itself
            path = display
        # Linux also has the abstract socket (a NUL first byte) Xvfb and Xorg listen on.
        abstract = "\0" + path
        return (_connects(socket.AF_UNIX, path)
                or (sys.platform.startswith("linux") and _connects(socket.AF_UNIX, abstract)))
    return _connects(socket.AF_INET, (host, 6000 + int(number)))


def _wayland_answers(name: str) -> bool:
    if not name:
        return False
    path = name if name.startswith("/") else os.path.join(
        os.environ.get("XDG_RUNTIME_DIR", ""), name)
    return _connects(socket.AF_UNIX, path)
