"""Runners: where the runs of a study execute.

Two runners share one small interface, `runner.execute(tasks, run_fn)`, an iterator
of `RunOutcome`s in the order the runs finish:

- `SerialRunner`: every run in this process, one after the other (tests, debugging).
- `DaskRunner`: a dask.distributed cluster. By default a LocalCluster on 127.0.0.1 with
  one single-threaded worker process per core, no dashboard, and RAYON_NUM_THREADS=1 in
  the workers (the Rust core runs on one thread per worker: `tennis.run(spec, threads=1)`);
  or an existing cluster given by its scheduler address ("tcp://HOST:8786").

Contract: `run_task` never raises: a failing run (any exception, or a worker process that
died) becomes an outcome with status "failed" and a one-line error, and the other runs
go on. Outcomes carry the worker's host and timing; the study process alone writes the
catalog, so workers need no shared file system.
"""

from __future__ import annotations

import ast
import contextlib
import logging
import os
import re
import socket
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

from tennis.errors import check_workers, usable_cores
from tennis.study.errors import StudyError
from tennis.study.interface import json_clean

CONNECT_TIMEOUT_S = 20.0
"""How long to keep trying to reach a --scheduler [s] (it may still be starting)."""
SCHEDULER_PROTOCOLS = ("tcp", "tls", "ws", "wss", "ucx", "inproc")
_SCHEDULER_ADDRESS = re.compile(r"^(?:([a-z]+)://)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):(\d{1,5})$")


@dataclass(frozen=True)
class RunTask:
    """One run to execute: spec_hash (its key) and spec (the dict handed to run_fn)."""

    spec_hash: str
    spec: dict


@dataclass(frozen=True)
class RunOutcome:
    """What one run returned. status "done" (summary set) or "failed" (error set).

    started_at / finished_at: unix time [s] on the worker; wall_s: run time [s]; host: worker host.
    """

    spec_hash: str
    status: str
    summary: dict | None
    error: str | None
    started_at: float | None
    finished_at: float | None
    wall_s: float | None
    host: str | None


def run_task(task: RunTask, run_fn: Callable[[dict], dict]) -> RunOutcome:
    """Execute one run on a worker; never raises (see the module docstring)."""
    os.environ.setdefault("RAYON_NUM_THREADS", "1")
    started_at = time.time()
    t0 = time.perf_counter()
    try:
        summary = run_fn(task.spec)
        if not isinstance(summary, dict):
            raise TypeError(f"the run function returned {type(summary).__name__}, expected a summary dict")
        summary, status, error = json_clean(summary), "done", None
    except Exception as err:  # recorded, so the other runs go on
        summary, status, error = None, "failed", error_line(err)
    wall_s = time.perf_counter() - t0
    return RunOutcome(
        spec_hash=task.spec_hash,
        status=status,
        summary=summary,
        error=error,
        started_at=started_at,
        finished_at=started_at + wall_s,
        wall_s=wall_s,
        host=socket.gethostname(),
    )


def error_line(err: BaseException) -> str:
    """"Type: message" on one line; a diverging run (SimulationError) as its diagnosis text."""
    text = diagnosis_text(err.args) if type(err).__name__ == "SimulationError" else str(err)
    message = " | ".join(line.strip() for line in text.splitlines() if line.strip())
    return f"{type(err).__name__}: {message}" if message else type(err).__name__


def diagnosis_text(args: tuple) -> str:
    """The text of a SimulationError's arguments (message, time [s], step, part, element, node):
    the core's message already says the kind, the time in ms, the step and the part, element
    and node where known; a bare message gets the rest appended."""
    if not args or not isinstance(args[0], str):
        return " ".join(map(str, args))
    message, rest = args[0], list(args[1:6]) + [None] * (6 - len(args[:6]))
    time_s, step, part, element, node = rest
    if " at t = " in message or not any(v is not None for v in rest):
        return message
    where = [f"at t = {time_s * 1e3:.4f} ms" if isinstance(time_s, (int, float)) else None,
             None if step is None else f"step {step}", None if part is None else f"part {part!r}",
             None if element is None else f"element {element}", None if node is None else f"node {node}"]
    return f"{message} ({', '.join(w for w in where if w)})"


_RAW_DIAGNOSIS = re.compile(r"^SimulationError: (\(.*\))$")


def error_text(error: str | None) -> str | None:
    """A stored error line for people: a SimulationError recorded as its raw argument tuple
    (catalogs written before error_line read it) shown as its diagnosis text."""
    match = _RAW_DIAGNOSIS.match(error or "")
    if match:
        try:
            args = ast.literal_eval(match.group(1))
        except (ValueError, SyntaxError):
            return error
        if isinstance(args, tuple):
            return f"SimulationError: {diagnosis_text(args)}"
    return error


def worker_count_default() -> int:
    """One worker per core this process may use."""
    return usable_cores()


def scheduler_check(address) -> str:
    """address if it is a Dask scheduler address, PROTOCOL://HOST:PORT or HOST:PORT; else StudyError."""
    match = _SCHEDULER_ADDRESS.match(address) if isinstance(address, str) else None
    protocol, port = (match.group(1), int(match.group(3))) if match else (None, 0)
    if match is None or not 1 <= port <= 65535 or (protocol is not None and protocol not in SCHEDULER_PROTOCOLS):
        raise StudyError(
            f"--scheduler {address!r}: expected the address of a Dask scheduler, tcp://HOST:PORT or HOST:PORT "
            f"(port 1..65535; also {', '.join(p + '://' for p in SCHEDULER_PROTOCOLS[1:])}), e.g. tcp://127.0.0.1:8786"
        )
    return address


class SerialRunner:
    """Every run in this process, in order."""

    description = "serial (this process)"

    def __enter__(self) -> SerialRunner:
        return self

    def __exit__(self, *exc) -> None:
        pass

    def execute(self, tasks: Sequence[RunTask], run_fn: Callable[[dict], dict]) -> Iterator[RunOutcome]:
        for task in tasks:
            yield run_task(task, run_fn)


class DaskRunner:
    """Runs on a dask.distributed cluster.

    workers: local worker processes (default: one per core); scheduler: address of an
    existing cluster ("tcp://HOST:8786"), instead of a local one; client: an existing
    dask.distributed Client (e.g. of a dask-jobqueue cluster), used and left open.
    Enter it (`with DaskRunner(...) as runner:`) to keep one cluster over several
    `execute` calls; otherwise each call starts and stops its own.
    """

    def __init__(self, *, workers: int | None = None, scheduler: str | None = None, client=None):
        if sum(x is not None for x in (workers, scheduler, client)) > 1:
            raise StudyError("give at most one of --workers (local cluster) and --scheduler (existing cluster)")
        if workers is not None:
            workers = check_workers("--workers", workers)
        if scheduler is not None:
            scheduler_check(scheduler)
        self.workers = workers
        self.scheduler = scheduler
        self._client = client
        self._client_given = client is not None
        self._owned = contextlib.ExitStack()

    @property
    def description(self) -> str:
        if self.scheduler:
            return f"dask cluster at {self.scheduler}"
        if self._client_given:
            return "dask cluster (given client)"
        return f"dask local cluster, {self.workers or worker_count_default()} worker processes"

    def __enter__(self) -> DaskRunner:
        if self._client is None:
            self._client = self._owned.enter_context(self._connect())
        return self

    def __exit__(self, *exc) -> None:
        self._owned.close()
        if not self._client_given:
            self._client = None

    def execute(self, tasks: Sequence[RunTask], run_fn: Callable[[dict], dict]) -> Iterator[RunOutcome]:
        if not tasks:
            return
        if self._client is None:
            with self:
                yield from self._execute(tasks, run_fn)
        else:
            yield from self._execute(tasks, run_fn)

    def _execute(self, tasks, run_fn):
        from distributed import as_completed

        client = self._client
        # one graph update for all runs, so the scheduler queues them and hands each
        # worker one run at a time
        keys = [f"tennis-run-{task.spec_hash[:16]}-{os.urandom(4).hex()}" for task in tasks]
        futures = dict(zip(client.map(run_task, tasks, [run_fn] * len(tasks), key=keys, pure=False), tasks))
        try:
            for future in as_completed(futures):
                task = futures[future]
                try:
                    outcome = future.result()
                except Exception as err:  # the worker died (KilledWorker) or similar
                    outcome = RunOutcome(task.spec_hash, "failed", None, error_line(err), None, None, None, None)
                future.release()
                yield outcome
        finally:
            client.cancel([f for f in futures if not f.done()])

    @contextlib.contextmanager
    def _connect(self):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise StudyError(
                "dask.distributed is not installed (the 'study' extra); install it or use --runner serial"
            ) from None
        if self.scheduler:
            try:
                client = Client(self.scheduler, timeout=f"{CONNECT_TIMEOUT_S}s")
            except (OSError, TimeoutError, ValueError) as err:
                raise StudyError(f"--scheduler {self.scheduler}: cannot connect: {err}") from None
            with client:
                yield client
            return
        import dask

        # the nanny writes its workers' pre-spawn environment (one BLAS thread) and a
        # PYTHONHASHSEED into this process's os.environ and leaves them there; put them
        # back when the cluster closes
        spawn_keys = [*dask.config.get("distributed.nanny.pre-spawn-environ", {}), "PYTHONHASHSEED"]
        saved = {key: os.environ.get(key) for key in spawn_keys}
        try:
            # one run at a time per worker: a run that crashes its worker takes no queued run with it
            with dask.config.set({"distributed.scheduler.worker-saturation": 1.0}):
                cluster = LocalCluster(
                    n_workers=self.workers or worker_count_default(),
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address=None,
                    env={"RAYON_NUM_THREADS": "1"},
                )
            # shut down in order: the client, then the cluster (which closes its workers before its
            # scheduler); a worker's heartbeat caught by its own shutdown is not logged
            # (HeartbeatAtShutdown)
            with cluster:
                with Client(cluster) as client:
                    client.register_worker_callbacks(setup=quiet_shutdown)
                    yield client
        finally:
            for key, value in saved.items():
                if value is None:
                    os.environ.pop(key, None)
                else:
                    os.environ[key] = value


HEARTBEAT_FAILED = "Failed to communicate with scheduler during heartbeat"
_SHUTTING_DOWN = {"closing", "closing_gracefully", "closed", "failed"}


class HeartbeatAtShutdown(logging.Filter):
    """Drops the heartbeat failure that a worker's own shutdown causes.

    When a study ends, its LocalCluster closes its workers, then its scheduler; a worker
    whose heartbeat is in flight while it closes logs HEARTBEAT_FAILED with a 25-line
    traceback, although nothing went wrong. Only that record, and only once the worker is
    shutting down: the same message from a running worker (a real connection problem) is kept.
    """

    def __init__(self, worker):
        super().__init__()
        self.worker = worker

    def filter(self, record: logging.LogRecord) -> bool:
        closing = getattr(getattr(self.worker, "status", None), "name", None) in _SHUTTING_DOWN
        return not (closing and record.getMessage().startswith(HEARTBEAT_FAILED))


def quiet_shutdown(dask_worker) -> None:
    """Worker set-up of a local cluster: HeartbeatAtShutdown on the worker's logger."""
    logging.getLogger("distributed.worker").addFilter(HeartbeatAtShutdown(dask_worker))
