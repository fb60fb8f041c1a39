"""The Dask runner: a LocalCluster of 2 single-threaded worker processes on 127.0.0.1."""

import os

import pytest
from tennis.study.interface import Backend
from tennis.study.catalog import Catalog
from tennis.study.engine import study_run
from tennis.study.fake import FakeRun, fake_spec_check, fake_worker_probe
from tennis.study.runner import DaskRunner, RunTask
from tennis.study.spec import study_from_toml

pytestmark = pytest.mark.dask

STUDY = """
[base]
kind = "ball-surface"
mesh = "coarse"
[axes]
speed = [10.0, 12.0, 14.0, 16.0, 18.0, 20.0, 22.0, 24.0]
"""


@pytest.fixture(scope="module")
def runner():
    with DaskRunner(workers=2) as runner:
        yield runner


def test_a_closed_runner_leaves_the_environment_as_it_found_it(monkeypatch):
    """The nanny writes its workers' pre-spawn environment (one BLAS thread) into this process's
    os.environ; a closed runner puts it back, so a later subprocess keeps its BLAS threads."""
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    monkeypatch.delenv("PYTHONHASHSEED", raising=False)
    monkeypatch.setenv("OMP_NUM_THREADS", "3")
    with DaskRunner(workers=1):
        pass
    assert "OPENBLAS_NUM_THREADS" not in os.environ
    assert "PYTHONHASHSEED" not in os.environ
    assert os.environ["OMP_NUM_THREADS"] == "3"
    # a value it replaces comes back too: the nanny sets its own seed over "0"
    monkeypatch.setenv("PYTHONHASHSEED", "0")
    with DaskRunner(workers=1):
        pass
    assert os.environ["PYTHONHASHSEED"] == "0"


def test_local_cluster_workers(tmp_path, runner):
    backend = Backend(spec_check=fake_spec_check, run_fn=fake_worker_probe, name="probe")
    report = study_run(study_from_toml(STUDY), tmp_path / "s", backend=backend, runner=runner, progress=False)
    assert (report.done, report.failed) == (8, 0)
    assert runner.description == "dask local cluster, 2 worker processes"
    rows = Catalog(tmp_path / "s" / "catalog.sqlite").runs()
    assert {r.outputs["rayon_threads"] for r in rows} == {1}
    assert {r.outputs["worker_threads"] for r in rows} == {1}
    assert all(r.outputs["worker_address"].startswith("tcp://127.0.0.1:") for r in rows)
    assert runner._client.scheduler.address.startswith("tcp://127.0.0.1:")
    assert runner._client.dashboard_link is None or "127.0.0.1" in runner._client.dashboard_link


def test_failures_and_dead_workers_are_recorded(tmp_path, runner):
    study = study_from_toml(STUDY.replace("12.0", "13.0"))
    backend = Backend(spec_check=fake_spec_check, run_fn=fake_worker_probe, name="probe")
    report = study_run(study, tmp_path / "s", backend=backend, runner=runner, progress=False)
    fails = Catalog(tmp_path / "s" / "catalog.sqlite").runs(statuses=["failed"])
    assert (report.done, report.failed) == (7, 1), [(f.inputs, f.error) for f in fails]
    (failed,) = fails
    assert failed.inputs == {"speed": 13.0}
    assert "KilledWorker" in failed.error or "died" in failed.error

    backend = Backend(spec_check=fake_spec_check, run_fn=FakeRun(fail_speed_above=19.0), name="fake")
    report = study_run(study_from_toml(STUDY), tmp_path / "t", backend=backend, runner=runner, progress=False)
    assert (report.done, report.failed) == (5, 3)
    errors = {r.error for r in Catalog(tmp_path / "t" / "catalog.sqlite").runs(statuses=["failed"])}
    message = "FakeSimulationError: fake run diverged at speed {} m/s (test double)"
    assert errors == {message.format(v) for v in (20.0, 22.0, 24.0)}


def test_execute_yields_every_task(runner):
    tasks = [RunTask(f"h{i}", {"speed": 10.0 + i}) for i in range(5)]
    outcomes = list(runner.execute(tasks, FakeRun()))
    assert sorted(o.spec_hash for o in outcomes) == [t.spec_hash for t in tasks]
    assert list(runner.execute([], FakeRun())) == []


def test_a_worker_shutting_down_drops_only_its_heartbeat_failure():
    import logging

    from distributed.core import Status
    from tennis.study.runner import HEARTBEAT_FAILED, HeartbeatAtShutdown

    class Worker:
        status = Status.running

    worker = Worker()
    quiet = HeartbeatAtShutdown(worker)

    def record(message):
        return logging.LogRecord("distributed.worker", logging.ERROR, __file__, 1, message, None, None)

    heartbeat = record(HEARTBEAT_FAILED + ".")
    assert quiet.filter(heartbeat)  # a running worker that cannot reach its scheduler: kept
    worker.status = Status.closing
    assert not quiet.filter(heartbeat)
    assert quiet.filter(record("Compute Failed"))  # anything else: kept


def test_a_local_dask_study_ends_without_a_traceback(tmp_path):
    import os
    import subprocess
    import sys

    (tmp_path / "s.toml").write_text(STUDY)
    env = {**os.environ, "TENNIS_STUDY_FAKE": "sleep:0.1"}
    done = subprocess.run([sys.executable, "-m", "tennis.study.cli", "run", "s.toml", "--workers", "2", "--no-progress"],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("8 runs in s: 8 done, 0 failed")
    assert "Traceback" not in done.stderr and "ERROR" not in done.stderr, done.stderr
