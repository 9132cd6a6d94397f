"""The match and replay windows under the dummy video driver, driven by synthetic
key events; the keyboard controller; GIF export."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pygame
import pytest
from PIL import Image

from soccer_sim.controllers.keyboard import KeyboardController
from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.render.hud import match_hud
from soccer_sim.render.match_window import MatchWindow, ReplayWindow
from soccer_sim.render.video import gif_of_recording, record_gif_of_match
from soccer_sim.replay.recording import Recorder, load


def key(kind: int, k: int, mod: int = 0) -> None:
    pygame.event.post(pygame.event.Event(kind, key=k, mod=mod))


def test_keyboard_controller_from_key_names() -> None:
    m = Match(MatchSpec(duration=5.0))
    obs = m.observations()[0]
    kb = KeyboardController()
    kb.reset(obs)
    assert kb.act(obs).v == 0 and kb.act(obs).omega == 0
    kb.set_keys({"up", "left"})
    c = kb.act(obs)
    assert c.v == pytest.approx(obs.robot_spec.max_speed) and c.omega > 0
    kb.set_keys({"s", "d"})
    c = kb.act(obs)
    assert c.v < 0 and c.omega < 0


def test_human_drives_a_robot_with_synthetic_keys() -> None:
    window = MatchWindow(lambda: Match(MatchSpec(duration=30.0, yellow="idle")),
                         human=("blue", 0), size=(400, 340))
    try:
        m = window.match
        rid = window.selected
        assert rid == m.teams["blue"][0] and m.controller_of(rid) is window.keyboard
        start = m.world.robot_state(rid)
        key(pygame.KEYDOWN, pygame.K_UP)
        window.run(max_frames=30, realtime=False)  # half a second at 60 fps
        moved = m.world.robot_state(rid)
        heading = (math.cos(start.theta), math.sin(start.theta))
        ahead = (moved.x - start.x) * heading[0] + (moved.y - start.y) * heading[1]
        assert ahead > 0.3  # ~0.5 s near 1.5 m/s, forward along its heading
        key(pygame.KEYUP, pygame.K_UP)
        key(pygame.KEYDOWN, pygame.K_LEFT)
        window.run(max_frames=45, realtime=False)
        assert m.world.robot_state(rid).theta > moved.theta + 1.0  # turned left
        key(pygame.KEYUP, pygame.K_LEFT)
        # Tab hands the keyboard to the next blue robot; the old one gets its AI back.
        key(pygame.KEYDOWN, pygame.K_TAB)
        window.run(max_frames=46, realtime=False)
        assert window.selected == m.teams["blue"][1]
        assert m.controller_of(rid) is not window.keyboard
        # Space pauses: the clock stops; N steps one tick.
        key(pygame.KEYDOWN, pygame.K_SPACE)
        window.run(max_frames=47, realtime=False)
        t = m.time
        window.run(max_frames=55, realtime=False)
        assert m.time == t and window.paused
        key(pygame.KEYDOWN, pygame.K_n)
        window.run(max_frames=56, realtime=False)
        assert m.time == pytest.approx(t + m.spec.control_dt)
        # + doubles the speed; R restarts; Esc quits.
        key(pygame.KEYDOWN, pygame.K_PLUS)
        key(pygame.KEYDOWN, pygame.K_r)
        window.run(max_frames=57, realtime=False)
        assert window.speed == 2.0 and window.match is not m and window.match.time == 0.0
        key(pygame.KEYDOWN, pygame.K_ESCAPE)
        window.run(realtime=False)
        assert window.quit
        frame = window.renderer.rgb_array()
        assert frame.shape == (340, 400, 3)
        assert (frame.reshape(-1, 3) == (40, 110, 235)).all(axis=1).any()  # blue robots
    finally:
        window.close()


def test_hud_lines() -> None:
    lines = match_hud({"blue": 2, "yellow": 1}, 12.34, 60.0,
                      {"blue": "default_ai", "yellow": "idle"}, selected="blue robot 0",
                      paused=True)
    assert lines[0] == "BLUE 2 - 1 YELLOW"
    assert "12.3 / 60 s" in lines[1] and "idle" in lines[2]
    assert "you: blue robot 0" in lines and any("PAUSED" in s for s in lines)


@pytest.fixture(scope="module")
def short_recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    m = Match(MatchSpec(duration=4.0, seed=1))
    r = Recorder(m)
    m.run()
    return r.save(tmp_path_factory.mktemp("w") / "short.npz")


def test_replay_window_plays_and_seeks(short_recording: Path) -> None:
    rec = load(short_recording)
    window = ReplayWindow(rec, size=(400, 340))
    try:
        window.run(max_frames=30, realtime=False)
        assert window.tick == 30  # 0.5 s at speed 1 = 30 ticks of 1/60 s
        key(pygame.KEYDOWN, pygame.K_SPACE)
        key(pygame.KEYDOWN, pygame.K_RIGHT)
        window.run(max_frames=31, realtime=False)
        assert window.paused and window.tick == 90
        key(pygame.KEYDOWN, pygame.K_COMMA)
        window.run(max_frames=32, realtime=False)
        assert window.tick == 89
        key(pygame.KEYDOWN, pygame.K_END)
        window.run(max_frames=33, realtime=False)
        assert window.tick == rec.ticks
        # What is drawn is the recorded state: the ball is where the recording says.
        frame = window.renderer.rgb_array()
        bx, by = rec.ball[rec.ticks, :2]
        u, v = window.renderer.transform.to_screen(float(bx), float(by))
        patch = frame[int(v) - 2:int(v) + 3, int(u) - 2:int(u) + 3].reshape(-1, 3).astype(int)
        # Orange (the HUD panel may darken it): red well above green above blue.
        r, g, b = patch[:, 0], patch[:, 1], patch[:, 2]
        assert ((r > 1.4 * g) & (g > b)).all()
    finally:
        window.close()


def test_gif_export(tmp_path: Path, short_recording: Path) -> None:
    m = Match(MatchSpec(duration=2.0, seed=0))
    result, path = record_gif_of_match(m, tmp_path / "m.gif", fps=10, size=(240, 200))
    assert result.ticks == 120
    with Image.open(path) as im:
        assert getattr(im, "n_frames", 1) == 21  # t = 0, 0.1, ..., 2.0 s
        assert im.info["duration"] == 100
        im.seek(10)
        rgb = np.asarray(im.convert("RGB")).reshape(-1, 3).astype(int)
        assert (np.abs(rgb - (250, 208, 30)).sum(axis=1) < 40).any()  # yellow robots
    out = gif_of_recording(load(short_recording), tmp_path / "r.gif", fps=5, size=(240, 200))
    with Image.open(out) as im:
        assert getattr(im, "n_frames", 1) == 21  # 4 s at 5 fps, plus the first frame


def test_a_human_match_records_verifies_and_exports(tmp_path: Path) -> None:
    from soccer_sim.render.video import GifWriter
    from soccer_sim.replay.recording import verify

    recorders: list[Recorder] = []
    gifs: list[GifWriter] = []

    def record(m: Match) -> Recorder:
        recorders.append(Recorder(m))
        return recorders[-1]

    def gif(m: Match) -> GifWriter:
        w = m.world
        gifs.append(GifWriter(m.field, [w.robot_team(i) for i in w.robot_ids],
                              [w.robot_spec(i) for i in w.robot_ids], fps=10,
                              control_dt=w.control_dt, size=(240, 200)))
        return gifs[-1]

    window = MatchWindow(lambda: Match(MatchSpec(duration=3.0, seed=2)), human=("yellow", 0),
                         size=(320, 280), record=record, gif_factory=gif)
    try:
        key(pygame.KEYDOWN, pygame.K_DOWN)
        key(pygame.KEYDOWN, pygame.K_RIGHT)
        # past the end (3 s, plus 1.5 s under a goal's banner): the clock stops at 3 s
        window.run(max_frames=300, realtime=False)
    finally:
        window.close()
    assert window.match.finished and window.match.time == pytest.approx(3.0)
    path = recorders[-1].save(tmp_path / "human.npz")
    rec = load(path)
    assert [r["controller"] for r in rec.meta["robots"]][3] == "human"
    assert rec.commands[10, 3, 0] < 0 and rec.commands[10, 3, 1] < 0  # back and right
    assert verify(rec).ok  # re-simulated from the recorded commands, not the keyboard
    assert gifs[-1].frames == 31  # drawn and streamed out, none held in memory
    from PIL import Image, ImageSequence

    with Image.open(gifs[-1].save(tmp_path / "human.gif")) as im:
        # 31 frames 0.1 s apart (repeated pictures merged into longer ones)
        assert sum(f.info["duration"] for f in ImageSequence.Iterator(im)) == 3100


def test_hud_shows_a_benched_robot_live_and_in_replay(tmp_path: Path) -> None:
    from soccer_sim.sim.observation import Command

    class Fails:
        name = "fails"

        def reset(self, observation: object, *, seed: int = 0) -> None:
            pass

        def act(self, observation: object) -> Command:
            if observation.time > 0.5:  # type: ignore[attr-defined]
                return Command(float("nan"), 0.0)
            return Command(0.3, 0.0)

    recorders: list[Recorder] = []

    def record(m: Match) -> Recorder:
        recorders.append(Recorder(m))
        return recorders[-1]

    window = MatchWindow(lambda: Match(MatchSpec(duration=2.0, seed=3),
                                       controllers={1: Fails()}),
                         size=(320, 280), record=record)
    try:
        window.run(max_frames=20, realtime=False)
        assert not any("benched" in line for line in window._hud(window.match))
        window.run(max_frames=60, realtime=False)
        lines = window._hud(window.match)
        assert "benched (controller error): blue 1 at 0.5 s" in lines
        assert "blue: default_ai + fails:1" in lines[2]
    finally:
        window.close()
    # A human's Tab skips the benched robot (blue 1): 0 -> 2 -> 0.
    tab = MatchWindow(lambda: Match(MatchSpec(duration=2.0, seed=3),
                                    controllers={1: Fails()}),
                      human=("blue", 0), size=(320, 280))
    try:
        tab.run(max_frames=60, realtime=False)
        assert 1 in tab.match.benched
        seen = []
        for _ in range(3):
            tab.select_next()
            seen.append(tab.match.teams["blue"].index(tab.selected))  # type: ignore[arg-type]
        assert seen == [2, 0, 2]
    finally:
        tab.close()
    rec = load(recorders[-1].save(tmp_path / "b.npz"))
    replay = ReplayWindow(rec, size=(320, 280))
    try:
        assert not any("benched" in line for line in replay.hud())  # tick 0
        key(pygame.KEYDOWN, pygame.K_END)
        replay.run(max_frames=1, realtime=False)
        assert "benched (controller error): blue 1 at 0.5 s" in replay.hud()
    finally:
        replay.close()
