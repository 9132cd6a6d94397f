"""Where games are played: a pool of local worker processes, or a dask cluster.

Both play whole games (:func:`~soccer_sim.tournament.play.play_game`), never
steps, and hand each finished record to a callback in the parent, which
writes it to disk before anything else. A game's record does not depend on
where it was played.

The local pool is our own: ``N`` processes, each fed one game at a time over
a pipe, so that when one dies (a controller that segfaults, ``os._exit``, the
OOM killer) the parent knows which game it was playing. The dead worker is
replaced and its game retried once; a second death forfeits the game.
Workers are started by a fork server that has imported the game code once,
and they play in their main thread (the per-act budget's timer signal needs
it).
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import os
import time
import traceback
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from multiprocessing.connection import Connection, wait
from typing import Any

from ..errors import ClusterLost, StrictStop
from .play import game_drill, play_game
from .schedule import Game
from .spec import Tournament

OnResult = Callable[[dict[str, Any]], bool]  # returns False to stop the run
MAX_ATTEMPTS = 2  # a game whose worker died is retried once, then forfeited


def died_record(tournament: Tournament, game: Game, how: str) -> dict[str, Any]:
    """The forfeit recorded for a game whose worker died on every attempt."""
    reason = f"the worker process died ({how}) on each of {MAX_ATTEMPTS} attempts"
    base = {"game": game.id, "digest": tournament.digest, "kind": game.kind,
            "event": game.event, "round": game.round, "seed": game.seed}
    if game.kind == "drill":
        return {**base, "entrant": game.entrants[0],
                "drill": game_drill(tournament, game).name, "success": False,
                "intercept_time": None, "path_length": 0.0, "min_distance": None,
                "duration": 0.0, "forfeit": reason, "wall_time": 0.0}
    blue, yellow = game.entrants
    # in-process, the parent cannot tell whose code killed the worker: neither side scores
    return {**base, "leg": game.leg, "blue": blue, "yellow": yellow, "score": [0, 0],
            "time": 0.0, "forfeit": {"team": "both", "time": 0.0, "entrant": None,
                                     "reason": reason}, "wall_time": 0.0}


# ------------------------------------------------------------------- local pool
def _worker(conn: Connection, tournament: Tournament, strict: bool, cwd: str,
            logs: str | None = None) -> None:
    """A pool worker: play games as they come until told to stop."""
    import os
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C
    # SIGTERM (to the whole process group) ends a worker at once and quietly: its game
    # is not on disk, so the resume plays it again
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    # the fork server keeps the directory it started in; file.py:Class names are
    # found from the parent's, as everywhere else
    os.chdir(cwd)
    while True:
        try:
            game = conn.recv()
        except EOFError:
            return
        if game is None:
            return
        answer: tuple[str, Any]
        try:
            answer = ("done", play_game(tournament, game, strict=strict, logs=logs))
        except BaseException as exc:
            text = traceback.format_exc()
            failure = getattr(exc, "failure", None)  # reported from an isolated controller
            if getattr(failure, "traceback", ""):
                text = failure.traceback + text  # type: ignore[union-attr]
            answer = ("raise", text)
        try:
            conn.send(answer)
        except OSError:  # the parent is gone (killed, or stopping): nobody to tell
            return


class _Slot:
    def __init__(self, ctx: Any, tournament: Tournament, strict: bool,
                 logs: str | None = None) -> None:
        self.conn, child = ctx.Pipe(duplex=True)
        self.process = ctx.Process(target=_worker,
                                   args=(child, tournament, strict, os.getcwd(), logs),
                                   daemon=False)  # a worker may fork isolated controllers
        self.process.start()
        child.close()
        self.game: Game | None = None

    def exit_text(self) -> str:
        self.process.join(5)
        code = self.process.exitcode
        if code is None:
            return "unresponsive"
        return f"signal {-code}" if code < 0 else f"exit status {code}"

    def stop(self) -> None:
        try:
            self.conn.send(None)
        except OSError:
            pass
        self.process.join(2)
        if self.process.is_alive():
            self.process.kill()
            self.process.join()
        self.conn.close()


class ProcessPool:
    """``workers`` local processes playing one game at a time each."""

    def __init__(self, tournament: Tournament, workers: int, *, strict: bool = False,
                 logs: str | os.PathLike[str] | None = None) -> None:
        self.tournament = tournament
        self.workers = max(1, workers)
        self.strict = strict
        # where the controllers' output goes (play_game's ``logs``), absolute: workers
        # change directory
        self.logs = None if logs is None else os.path.abspath(logs)
        self.ctx = mp.get_context("forkserver")
        # the game code and the bundled laws, imported once in the server, not per worker
        self.ctx.set_forkserver_preload(["soccer_sim.tournament.play", "soccer_sim.controllers"])
        self.replaced = 0  # workers that died and were replaced
        self.parent_time = 0.0  # s the parent spent handling results (writing, feeding)

    def run(self, games: Iterable[Game], on_result: OnResult) -> None:
        """Play ``games``; ``on_result`` gets each record as it finishes."""
        todo: Iterator[Game] = iter(games)
        retry: deque[Game] = deque()
        attempts: dict[str, int] = {}
        slots = [_Slot(self.ctx, self.tournament, self.strict, self.logs)
                 for _ in range(self.workers)]
        stopping = False

        def feed(slot: _Slot) -> None:
            game = retry.popleft() if retry else next(todo, None)
            slot.game = game
            if game is not None:
                slot.conn.send(game)

        try:
            for slot in slots:
                feed(slot)
            while any(s.game is not None for s in slots):
                busy = [s for s in slots if s.game is not None]
                ready = wait([s.conn for s in busy] + [s.process.sentinel for s in busy])
                handling = time.perf_counter()
                for slot in busy:
                    if slot.conn not in ready and slot.process.sentinel not in ready:
                        continue
                    game = slot.game
                    assert game is not None
                    message = None
                    if slot.conn in ready:
                        try:
                            message = slot.conn.recv()
                        except (EOFError, OSError):
                            message = None
                    if message is None:  # the worker died with this game
                        how = slot.exit_text()
                        slot.conn.close()
                        slots[slots.index(slot)] = new = _Slot(self.ctx, self.tournament,
                                                               self.strict, self.logs)
                        self.replaced += 1
                        attempts[game.id] = attempts.get(game.id, 0) + 1
                        if attempts[game.id] < MAX_ATTEMPTS:
                            retry.appendleft(game)
                        elif on_result(died_record(self.tournament, game, how)) is False:
                            stopping = True
                        if stopping:
                            new.game = None
                        else:
                            feed(new)
                        continue
                    kind, value = message
                    if kind == "raise":
                        raise StrictStop(value)
                    # the worker gets its next game before this result is written, so
                    # it does not wait for the fsync
                    if stopping:
                        slot.game = None
                    else:
                        feed(slot)
                    if on_result(value) is False:
                        stopping = True
                self.parent_time += time.perf_counter() - handling
        finally:
            for slot in slots:
                if slot.game is not None and slot.process.is_alive():
                    slot.process.kill()
                slot.stop()


# ------------------------------------------------------------------------- dask
def _connection_lost(exc: BaseException) -> bool:
    """Whether ``exc`` says the client lost its scheduler (futures cancelled for that
    reason, a closed comm, a refused or timed-out connection)."""
    from distributed.comm.core import CommClosedError

    text = str(exc)
    return (isinstance(exc, CommClosedError | ConnectionError | TimeoutError)
            or "scheduler-connection-lost" in text or "lost the connection" in text)


def _why(exc: BaseException) -> str:
    lines = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {lines[0]}" if lines else type(exc).__name__


@contextmanager
def _sigint_ignored() -> Iterator[None]:
    """SIGINT ignored meanwhile (in the main thread; elsewhere nothing changes): the
    processes spawned meanwhile keep ignoring it (an ignored signal stays ignored
    through exec)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _dask_play(tournament: Tournament, game: Game, strict: bool,
               logs: str | None = None) -> dict[str, Any]:
    return play_game(tournament, game, strict=strict, logs=logs)


class DaskExecutor:
    """Games as dask tasks: ``address`` of a running scheduler, or ``"local"`` for a
    :class:`distributed.LocalCluster` of ``workers`` single-threaded worker processes on
    127.0.0.1. A task whose worker dies is retried once by the scheduler, then forfeited
    (``distributed.scheduler.allowed-failures`` = 1; set it on your own scheduler too)."""

    def __init__(self, tournament: Tournament, address: str, workers: int, *,
                 strict: bool = False, logs: str | os.PathLike[str] | None = None) -> None:
        self.tournament = tournament
        # where the controllers' output goes, on the worker's machine (play_game's logs)
        self.logs = None if logs is None else os.path.abspath(logs)
        self.address = address
        self.workers = max(1, workers)
        self.strict = strict

    def run(self, games: Iterable[Game], on_result: OnResult) -> None:
        """Play ``games`` on the cluster, at most a few per worker in flight."""
        try:
            import dask
            from distributed import Client, LocalCluster, as_completed
        except ImportError:
            from ..errors import ConfigError

            raise ConfigError("--dask needs dask.distributed: pip install "
                              "'soccer_sim[dask]'", key_path="--dask") from None
        settings = {"distributed.scheduler.allowed-failures": MAX_ATTEMPTS - 1,
                    # workers may fork isolated controllers: not daemonic processes
                    "distributed.worker.daemon": False,
                    "distributed.admin.tick.limit": "60s"}
        # distributed's constructors and close() have no annotations (no-untyped-call);
        # without dask installed they read as Any (unused-ignore)
        with dask.config.set(settings):
            cluster = None
            if self.address == "local":
                # its worker processes leave Ctrl-C to this one, which closes the
                # cluster, instead of each printing a KeyboardInterrupt traceback; and
                # they log nothing below CRITICAL (a heartbeat cut short by a stop is an
                # ERROR with a traceback; a game's failure is in its record anyway)
                # (every worker the nanny starts, a restarted one too, runs dask_worker's
                # setup: Ctrl-C left to this process, its stderr into OUT/logs)
                from .dask_worker import WORKER_LOG

                env = {} if self.logs is None else {
                    WORKER_LOG: os.path.join(self.logs, "dask-workers.log")}
                with _sigint_ignored():
                    cluster = LocalCluster(  # type: ignore[no-untyped-call, unused-ignore]
                        n_workers=self.workers, threads_per_worker=1, processes=True,
                        host="127.0.0.1", dashboard_address=None,
                        silence_logs=logging.CRITICAL, env=env,
                        preload=["soccer_sim.tournament.dask_worker"])
                client = Client(cluster)  # type: ignore[no-untyped-call, unused-ignore]
            else:
                try:
                    client = Client(  # type: ignore[no-untyped-call, unused-ignore]
                        self.address, timeout="20s")
                except (OSError, ValueError, TypeError) as exc:
                    from ..errors import ConfigError

                    raise ConfigError(f"cannot reach a dask scheduler at {self.address!r}: "
                                      f"{exc}", key_path="--dask") from None
            # the client logs its failed reconnections with tracebacks (and its batched
            # comm its closed connection, at INFO): a lost scheduler is reported once, by
            # ClusterLost
            quiet = [logging.getLogger(name) for name in ("distributed.client",
                                                          "distributed.batched")]
            levels = [logger.level for logger in quiet]
            for logger in quiet:
                logger.setLevel(logging.CRITICAL)
            try:
                self._run(client, as_completed, games, on_result)
            except ClusterLost:
                raise
            except Exception as exc:
                if client.status in ("running", "connecting") and not _connection_lost(exc):
                    raise
                raise ClusterLost(self.address, _why(exc)) from None
            finally:
                try:
                    client.close(timeout=10)  # type: ignore[no-untyped-call, unused-ignore]
                except Exception:  # (a scheduler already gone)
                    pass
                for logger, level in zip(quiet, levels, strict=True):
                    logger.setLevel(level)
                if cluster is not None:
                    cluster.close()

    def _run(self, client: Any, as_completed: Any, games: Iterable[Game],
             on_result: OnResult) -> None:
        from distributed import KilledWorker

        # The tournament (a few kB) goes with each task rather than scattered once: a
        # scattered copy is lost when every worker holding it dies (a controller that
        # kills its worker, retried on the other one).
        shared = self.tournament
        ncores = sum(client.nthreads().values()) or self.workers
        in_flight = 2 * ncores
        todo = iter(games)
        futures: dict[Any, Game] = {}

        def submit() -> Any:
            game = next(todo, None)
            if game is None:
                return None
            future = client.submit(_dask_play, shared, game, self.strict, self.logs,
                                   pure=False,
                                   key=f"game-{self.tournament.digest[:12]}-{game.id}")
            futures[future] = game
            return future

        queue = as_completed([f for f in (submit() for _ in range(in_flight)) if f])
        for future in queue:
            game = futures.pop(future)
            try:
                record = future.result()
            except KilledWorker as exc:
                record = died_record(self.tournament, game, f"dask: {exc.__class__.__name__}")
            except Exception:
                if self.strict:
                    raise StrictStop(traceback.format_exc()) from None
                raise
            if on_result(record) is False:
                for other in list(futures):
                    other.cancel()
                return
            nxt = submit()
            if nxt is not None:
                queue.add(nxt)
