"""FE runs in worker processes, never in the server's event loop.

Each run is one spawned process (multiprocessing, "spawn": the server's threads are not
forked) that builds the spec, calls ``tennis.run(spec, progress=..., record_interval=...)`` (the recorded
states: tennis.gui.recorded) and writes its
result files itself (tennis.gui.history), so a run that finished is kept even if the
server dies. The core's progress callback (tennis.progress) is sent back on a queue,
at most every ``PROGRESS_INTERVAL`` seconds. At most ``slots`` runs (the core count)
work at once; the rest wait in order. Cancel ends a waiting run at once and a working
one by terminating its process. A diverging run (SimulationError) is a failed run with
its diagnosis, the core's own message (as `tennis run` prints it, exit code 3); the server
goes on serving.

Test-only: with the environment variable ``TENNIS_GUI_TEST_DIVERGE_SPEED`` set to a speed [m/s],
a worker whose shot has that inbound speed kicks one ball node inwards at ``DIVERGE_KICK`` before
the impact run (``diverging``), a motion the explicit step cannot follow: the core's watchdog stops
the run a few steps in with its diagnosis (time, step, part, element, node). Only the worker
process reads the variable; nothing on the page can set it. The browser test of a diverging run
(tests/gui/test_divergence.py) starts the server with it.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import queue
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from tennis.gui.history import History
from tennis.errors import SimulationError, SpecError
from tennis.gui.history import store_result
from tennis.gui.recorded import RECORD_INTERVAL
from tennis.gui.swing_tab import landing
from tennis.study.interface import json_clean
from tennis.scenes import racket, run
from tennis.spec import spec_from_dict

#: the least time between two progress messages of a run [s]
PROGRESS_INTERVAL = 0.1
#: test-only: the inbound speed [m/s] of the shots whose run is made to diverge (``diverging``)
DIVERGE_ENV = "TENNIS_GUI_TEST_DIVERGE_SPEED"
#: test-only: the speed [m/s] one ball node is kicked at towards the ball's centre
DIVERGE_KICK = 1.0e4


@contextlib.contextmanager
def diverging(inputs: dict):
    """Test-only (``DIVERGE_ENV``): within it, a racket shot of the variable's inbound speed starts
    with its first ball node moving at DIVERGE_KICK towards the ball's centre, which the core's
    explicit step cannot follow: the run diverges and tennis.SimulationError carries the core's
    diagnosis. Without the variable, or for any other shot, it changes nothing."""
    speed = os.environ.get(DIVERGE_ENV)
    if not speed or inputs.get("speed") != float(speed):
        yield
        return
    launch = racket.launch

    def kicked(*args, **kwargs):
        x, v = launch(*args, **kwargs)
        inwards = x.mean(axis=0) - x[0]
        v = v.copy()
        v[0] += DIVERGE_KICK * inwards / (inwards @ inwards) ** 0.5
        return x, v

    racket.launch = kicked
    try:
        yield
    finally:
        racket.launch = launch


def failure_text(e: Exception) -> str:
    """One line on a failed run: a SimulationError's diagnosis (its first argument: the core's
    message, as `tennis run` prints it), a SpecError's message, else the error's type and text."""
    if isinstance(e, SimulationError):
        text = str(e.args[0]) if e.args else str(e)
    elif isinstance(e, (SpecError, RuntimeError)):
        text = str(e)
    else:
        text = f"{type(e).__name__}: {e}"
    return " ".join(text.split())


def _work(run_id: str, inputs: dict, folder: str, messages, flight_start=None) -> None:
    """The worker process: run ``inputs``, store the result, report on ``messages``; with ``flight_start``
    (a swing: where on the court the ball is struck [m]) also the ball's flight to its landing."""

    last = [0.0]

    def progress(stage: str, fraction: float) -> None:
        now = time.monotonic()
        if now - last[0] >= PROGRESS_INTERVAL or fraction >= 1.0:
            last[0] = now
            messages.put((run_id, "progress", {"stage": stage, "fraction": float(fraction), "at": time.time()}))

    messages.put((run_id, "started", {"at": time.time()}))
    try:
        with warnings.catch_warnings(record=True) as caught, diverging(inputs):
            warnings.simplefilter("always", RuntimeWarning)
            result = run(spec_from_dict(inputs), threads=int(os.environ.get("TENNIS_GUI_THREADS", "0")),
                         progress=progress, record_interval=RECORD_INTERVAL)
        store_result(Path(folder), result)
        flight = None if flight_start is None else json_clean(landing(result.summary, flight_start))
        messages.put((run_id, "done", {"summary": result.summary, "flight": flight,
                                       "warnings": [str(w.message) for w in caught]}))
    except Exception as e:  # a diverging run, bad input or anything else: a failed run, the server keeps serving
        messages.put((run_id, "failed", {"error": failure_text(e)}))


@dataclass
class Job:
    id: str
    inputs: dict
    status: str = "queued"
    stage: str = ""
    fraction: float = 0.0
    submitted: float = field(default_factory=time.time)
    first_progress: float | None = None
    error: str | None = None
    flight_start: tuple | None = None
    process: mp.Process | None = None


class Runner:
    """The run queue of one server; ``poll()`` (from a timer of the event loop) moves it on."""

    def __init__(self, history: History, slots: int | None = None):
        self.history = history
        self.slots = max(1, slots or os.cpu_count() or 1)
        self.context = mp.get_context("spawn")
        self.messages = self.context.Queue()
        self.jobs: dict[str, Job] = {}
        self.order: list[str] = []

    def submit(self, run_id: str, inputs: dict, flight_start=None) -> Job:
        job = Job(run_id, inputs, flight_start=flight_start)
        self.jobs[run_id] = job
        self.order.append(run_id)
        self.poll()
        return job

    def cancel(self, run_id: str) -> None:
        job = self.jobs.get(run_id)
        if job is None or job.status not in ("queued", "running"):
            return
        if job.process is not None and job.process.is_alive():
            job.process.terminate()
            job.process.join(5)
        self._finish(job, "cancelled")

    def working(self) -> list[Job]:
        return [j for j in self.jobs.values() if j.status == "running"]

    def waiting(self) -> list[Job]:
        return [self.jobs[i] for i in self.order if self.jobs[i].status == "queued"]

    def _finish(self, job: Job, status: str, **meta) -> None:
        job.status = status
        self.history.update(job.id, status=status, **meta)

    def poll(self) -> None:
        while True:
            try:
                run_id, kind, data = self.messages.get_nowait()
            except queue.Empty:
                break
            job = self.jobs.get(run_id)
            if job is None or job.status in ("cancelled",):
                continue
            if kind == "progress":
                job.stage, job.fraction = data["stage"], data["fraction"]
                if job.first_progress is None:
                    job.first_progress = data["at"]
            elif kind == "done":
                job.fraction = 1.0
                self._finish(job, "done", summary=data["summary"], warnings=data["warnings"], flight=data["flight"],
                             first_progress_s=(job.first_progress or time.time()) - job.submitted)
            elif kind == "failed":
                job.error = data["error"]
                self._finish(job, "failed", error=data["error"])
        for job in self.working():  # a worker that died without a word
            if job.process is not None and not job.process.is_alive() and job.process.exitcode not in (0, None):
                job.error = f"the worker process ended with exit code {job.process.exitcode}"
                self._finish(job, "failed", error=job.error)
        for job in self.waiting()[: max(0, self.slots - len(self.working()))]:
            folder = self.history.runs / job.id
            job.process = self.context.Process(target=_work, args=(job.id, job.inputs, str(folder), self.messages,
                                                                            job.flight_start),
                                               daemon=True)
            job.process.start()
            job.status = "running"
            self.history.update(job.id, status="running")

    def shutdown(self) -> None:
        for job in self.working():
            if job.process is not None:
                job.process.terminate()
