"""A tampered ``results.jsonl`` on resume, and output paths a spec must not steer: each
bad case is one line naming the file and line (exit 2), or dropped by ``--repair``."""

from __future__ import annotations

import json
import os
import shutil
import stat
from collections.abc import Callable
from pathlib import Path

import pytest

from soccer_sim.cli import main
from soccer_sim.tournament.store import default_out

SPEC = """\
name: {name}
entrants: {{a: pure_pursuit, b: "pure_pursuit[gain=3]"}}
events:
  drills:
    - {{drill: paper_line, seeds: 1}}
  matches:
    - {{field: vss, team_size: 1, duration: 2, pairs: 1}}
"""


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    capsys.readouterr()
    try:
        status = main(argv)
    except SystemExit as exc:
        status = int(exc.code or 0)
    out, err = capsys.readouterr()
    assert "Traceback" not in err, err
    return status, out, err


@pytest.fixture(scope="module")
def played(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """A spec and its finished results folder (played once for the module)."""
    root = tmp_path_factory.mktemp("played")
    spec = root / "t.yaml"
    spec.write_text(SPEC.format(name="t"))
    out = root / "out"
    assert main(["tournament", str(spec), "--out", str(out), "--workers", "1",
                 "--no-progress"]) == 0
    return spec, out


def _edit(path: Path, line: int, change: Callable[[dict], dict | str]) -> None:
    lines = path.read_text().splitlines()
    new = change(json.loads(lines[line]))
    lines[line] = new if isinstance(new, str) else json.dumps(new)
    path.write_text("\n".join(lines) + "\n")


def _first(kind: str, path: Path) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines())
                if json.loads(line)["kind"] == kind)


def _set(key: str, value: object) -> Callable[[dict], dict]:
    return lambda r: {**r, key: value}


def _play(team: str, key: str, value: object) -> Callable[[dict], dict]:
    return lambda r: {**r, "play": {**r["play"], team: {**r["play"][team], key: value}}}


TAMPERS: dict[str, tuple[str, Callable[[dict], dict | str], str]] = {
    "score as text": ("match", _set("score", "1-0"), "score"),
    "score of three": ("match", _set("score", [1, 0, 0]), "score"),
    "forged score": ("match", _set("score", [50, 0]), "more goals than"),
    "negative score": ("match", _set("score", [-1, 0]), "score"),
    "fractional score": ("match", _set("score", [0.5, 0]), "score"),
    "bool score": ("match", _set("score", [True, False]), "score"),
    "huge score": ("match", lambda r: json.dumps(r).replace('"score": [0, 0]',
                                                            '"score": [1' + "0" * 400 + ", 0]"),
                   "score"),
    "NaN score": ("match", lambda r: json.dumps(r).replace('"score": [0, 0]',
                                                           '"score": [NaN, 0]'), "score"),
    "time beyond the match": ("match", _set("time", 1e9), "time"),
    "NaN time": ("match", lambda r: json.dumps({**r, "time": float("nan")}), "time"),
    "sides swapped": ("match", lambda r: {**r, "blue": r["yellow"], "yellow": r["blue"]},
                      "blue/yellow"),
    "unknown entrant": ("match", _set("blue", "mallory"), "blue/yellow"),
    "forfeit of nobody": ("match", _set("forfeit", {"team": "red", "entrant": "x",
                                                    "reason": "x", "time": 0}), "forfeit"),
    "drill relabelled as a match": ("drill", _set("kind", "match"), "kind"),
    "match relabelled as a drill": ("match", _set("kind", "drill"), "kind"),
    "unknown game": ("drill", _set("game", "d9.9.a"), "not a game of the spec"),
    "other entrant's drill": ("drill", _set("entrant", "b"), "entrant"),
    "negative drill time": ("drill", _set("intercept_time", -1.0), "intercept_time"),
    "NaN drill time": ("drill", lambda r: json.dumps({**r, "intercept_time": float("nan")}),
                       "intercept_time"),
    "huge drill time": ("drill", lambda r: json.dumps(r).replace(
        '"intercept_time": ', '"intercept_time": 1' + "0" * 400 + ", \"x\": "),
        "intercept_time"),
    "drill time past its limit": ("drill", _set("intercept_time", 1e6), "beyond"),
    "success as text": ("drill", _set("success", "yes"), "success"),
    "seed changed": ("drill", _set("seed", 1), "seed"),
    "possession above 1": ("match", _play("blue", "possession", 1.5), "play.blue.possession"),
    "negative possession": ("match", _play("yellow", "possession", -0.1),
                            "play.yellow.possession"),
    "NaN possession": ("match", lambda r: json.dumps(_play("blue", "possession",
                                                           float("nan"))(r)),
                       "play.blue.possession"),
    "shares not summing to 1": ("match", lambda r: _play("yellow", "possession", 0.9)(
        _play("blue", "possession", 0.9)(r)), "sum to 1"),
    "negative shots": ("match", _play("blue", "shots", -1), "play.blue.shots"),
    "forged shots": ("match", _play("blue", "shots", 10**6), "play.blue.shots"),
    "fractional fouls": ("match", _play("yellow", "fouls", 0.5), "play.yellow.fouls"),
    "more on target than shots": ("match", lambda r: _play("blue", "on_target", 3)(
        _play("blue", "shots", 2)(r)), "more than its 2 shots"),
    "play key missing": ("match", lambda r: {**r, "play": {
        **r["play"], "blue": {k: v for k, v in r["play"]["blue"].items() if k != "fouls"}}},
        "play.blue"),
    "play of one team": ("match", lambda r: {**r, "play": {"blue": r["play"]["blue"]}},
                         "play "),
    "play as text": ("match", _set("play", "lots"), "play "),
    "not an object": ("drill", lambda r: "[1, 2]", "not a JSON result"),
    "garbage line": ("drill", lambda r: "{{{", "not a JSON result"),
}


# --repair is one path whatever the problem (drop the line, play its game again): it is
# run on a case of each kind (a match, a drill, the play, a line that is not JSON); the
# refusal is checked for every case. (Repairing all 36 took about 2 minutes of CI.)
REPAIRED = {"forged score", "sides swapped", "NaN drill time", "forged shots",
            "garbage line"}


@pytest.mark.parametrize("case", sorted(TAMPERS))
def test_tampered_line_is_one_line_then_repaired(case: str, played: tuple[Path, Path],
                                                 tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    spec, done = played
    out = tmp_path / "out"
    shutil.copytree(done, out)
    kind, change, needle = TAMPERS[case]
    results = out / "results.jsonl"
    before = (out / "standings.md").read_text()
    line = _first(kind, results)
    _edit(results, line, change)
    lines_before = len(results.read_text().splitlines())
    # a line in the middle, not the last: never taken for a torn write
    assert line < lines_before - 1
    argv = ["tournament", str(spec), "--out", str(out), "--workers", "1", "--no-progress"]
    status, _, err = run(argv, capsys)
    errors = [e for e in err.splitlines() if e.strip()]
    assert status == 2, err
    assert len(errors) == 1, err
    assert errors[0].startswith(f"{results}:{line + 1}:"), errors[0]
    assert needle in errors[0], errors[0]
    if case not in REPAIRED:
        return
    status, printed, err = run([*argv, "--repair"], capsys)
    assert status == 0, err
    assert "1 bad lines of results.jsonl dropped" in printed
    assert "1 games played" in printed
    assert (out / "standings.md").read_text() == before  # the game replayed as it was
    assert run(argv, capsys)[0] == 0


@pytest.mark.parametrize("forged", ["score", "play"])
def test_two_lines_for_one_game_are_refused_then_both_dropped(
        forged: str, played: tuple[Path, Path], tmp_path: Path,
        capsys: pytest.CaptureFixture[str]) -> None:
    # a copy of a match line with the score turned round or one more shot, put further
    # down: which of the two is the game's cannot be told, so neither counts (a
    # byte-identical copy counts once: tests/tournament/test_cli.py)
    spec, done = played
    out = tmp_path / "out"
    shutil.copytree(done, out)
    results = out / "results.jsonl"
    before = (out / "standings.md").read_text()
    lines = results.read_text().splitlines()
    line = _first("match", results)
    copy = json.loads(lines[line])
    if forged == "score":
        copy["score"] = copy["score"][::-1] if copy["score"][0] != copy["score"][1] \
            else [copy["score"][0] + 1, copy["score"][1]]
    else:
        copy["play"]["blue"]["shots"] += 1
    lines.insert(len(lines) - 1, json.dumps(copy))  # not last: never a torn write
    results.write_text("\n".join(lines) + "\n")
    argv = ["tournament", str(spec), "--out", str(out), "--workers", "1", "--no-progress"]
    status, _, err = run(argv, capsys)
    errors = [e for e in err.splitlines() if e.strip()]
    assert status == 2 and len(errors) == 1, err
    assert errors[0].startswith(f"{results}:{len(lines) - 1}:"), errors[0]
    assert f"game {copy['game']!r} is also on line {line + 1}" in errors[0], errors[0]
    status, printed, err = run([*argv, "--repair"], capsys)
    assert status == 0, err
    assert "2 bad lines of results.jsonl dropped" in printed
    assert "1 games played" in printed
    assert (out / "standings.md").read_text() == before
    games = [json.loads(x)["game"] for x in results.read_text().splitlines()]
    assert len(games) == len(set(games)) == len(lines) - 1  # the game once, replayed
    assert run(argv, capsys)[0] == 0


def test_valid_results_resume_unchanged(played: tuple[Path, Path], tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    spec, done = played
    out = tmp_path / "out"
    shutil.copytree(done, out)
    status, printed, _ = run(["tournament", str(spec), "--out", str(out), "--workers", "1",
                              "--no-progress"], capsys)
    assert status == 0
    assert "0 games played, 4 already done;" in printed


@pytest.mark.parametrize("name,folder", [
    ("../../../../elsewhere", "tournament-_.._.._.._elsewhere"),
    ("/abs/path", "tournament-_abs_path"),
    ("a\x00b", "tournament-a_b"),
    ("x" * 5000, "tournament-" + "x" * 69),
    ("", "tournament-t"),  # the file's stem
    ("quick", "tournament-quick"),
])
def test_default_out_stays_in_the_working_directory(
        name: str, folder: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    work = tmp_path / "a" / "b" / "c" / "work"
    work.mkdir(parents=True)
    monkeypatch.chdir(work)
    spec = work / "t.yaml"
    spec.write_text(SPEC.format(name=json.dumps(name)).replace(
        "    - {drill: paper_line, seeds: 1}\n  matches:\n"
        "    - {field: vss, team_size: 1, duration: 2, pairs: 1}\n",
        "    - {drill: paper_line, seeds: 1}\n"))
    status, _, err = run(["tournament", str(spec), "--workers", "1", "--no-progress"], capsys)
    assert status == 0, err
    assert sorted(p.name for p in work.iterdir()) == sorted(["t.yaml", folder])
    assert sorted(p.name for p in tmp_path.rglob("*") if p.is_dir()) == \
        sorted(["a", "b", "c", "work", folder])


def test_default_out_name() -> None:
    assert default_out("quick") == Path("tournament-quick")
    assert len(str(default_out("y" * 10_000))) == 80
    assert default_out("...") == Path("tournament-unnamed")


def test_empty_out_is_an_error(played: tuple[Path, Path],
                               capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run(["tournament", str(played[0]), "--out", "", "--no-progress"], capsys)
    assert status == 2
    assert err.strip() == "soccer-sim tournament: error: --out: the folder name is empty"


@pytest.mark.parametrize("make", ["fifo", "dir", "device"])
def test_results_that_are_not_a_file_are_refused(make: str, played: tuple[Path, Path],
                                                 tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    out.mkdir()
    results = out / "results.jsonl"
    if make == "fifo":
        os.mkfifo(results)
    elif make == "dir":
        results.mkdir()
    else:
        results.symlink_to("/dev/null")
        assert stat.S_ISCHR(results.stat().st_mode)
    status, _, err = run(["tournament", str(played[0]), "--out", str(out), "--workers", "1",
                          "--no-progress"], capsys)
    assert status == 2, err
    assert err.startswith(f"{results}:1:1:") and "not a regular file" in err, err
    assert len(err.strip().splitlines()) == 1


def test_stale_partials_are_removed_by_the_next_run(played: tuple[Path, Path], tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    spec, done = played
    out = tmp_path / "out"
    shutil.copytree(done, out)
    # what a save killed mid-write leaves: a partial of a process that is gone
    stale = [out / f".{name}.999999999.abcd1234.partial"
             for name in ("standings.md", "standings.csv", "standings.png")]
    for path in stale:
        path.write_text("half")
    status, _, err = run(["tournament", str(spec), "--out", str(out), "--workers", "1",
                          "--no-progress"], capsys)
    assert status == 0, err
    assert not [p for p in stale if p.exists()]


@pytest.mark.parametrize("entrant,needle", [
    ("{name: pure_pursuit, params: {gain: 1" + "0" * 400 + "}}", "too large for a float"),
    ('"pure_pursuit[gain=١٢]"', "expected a number"),
])
def test_entrant_params_refused_in_one_line(entrant: str, needle: str, tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    spec = tmp_path / "t.yaml"
    spec.write_text(SPEC.format(name="t").replace("{a: pure_pursuit,", f"{{a: {entrant},"))
    status, _, err = run(["tournament", str(spec), "--out", str(tmp_path / "o"),
                          "--no-progress"], capsys)
    assert status == 2, err
    assert len(err.strip().splitlines()) == 1 and needle in err, err
    assert err.startswith(f"{spec}:"), err
