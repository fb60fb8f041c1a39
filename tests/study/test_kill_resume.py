"""SIGKILL the study process mid-run: no finished run is lost, and the resume finishes the rest.

The study runs as `python -m tennis.study.cli run ...` with the fake simulator
(TENNIS_STUDY_FAKE=sleep:0.3), each finished run appending its spec to a log file.
"""

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest
from tennis.study.catalog import Catalog
from tennis.study.folder import StudyFolder

STUDY = """
[base]
kind = "ball-surface"
mesh = "coarse"
[axes]
speed = [10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0, 17.0, 18.0, 19.0, 20.0, 21.0]
"""


def study_process(tmp_path, log, extra):
    env = {**os.environ, "TENNIS_STUDY_FAKE": "sleep:0.3", "TENNIS_STUDY_FAKE_LOG": str(log)}
    command = [sys.executable, "-m", "tennis.study.cli", "run", str(tmp_path / "kill.toml"),
               "--out", str(tmp_path / "kill"), "--no-progress", *extra]
    return subprocess.Popen(command, env=env, cwd=tmp_path, start_new_session=True,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def done_count(path) -> int:
    if not path.exists():
        return 0
    try:
        with sqlite3.connect(path, timeout=5) as db:
            return db.execute("SELECT COUNT(*) FROM run WHERE status = 'done'").fetchone()[0]
    except sqlite3.OperationalError:  # the schema is being created
        return 0


def group_gone(pgid: int, timeout_s: float = 15.0) -> bool:
    """True once no process of the study's process group is left (workers exit with it)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.1)
    os.killpg(pgid, signal.SIGKILL)
    return False


def logged_speeds(log) -> list[float]:
    if not log.exists():
        return []
    return [json.loads(line)["speed"] for line in log.read_text().splitlines() if line.strip()]


@pytest.mark.parametrize("extra", [["--runner", "serial"], pytest.param(["--workers", "2"], marks=pytest.mark.dask)],
                         ids=["serial", "dask"])
def test_sigkill_then_resume(tmp_path, extra):
    (tmp_path / "kill.toml").write_text(STUDY)
    folder = StudyFolder(tmp_path / "kill")
    first_log, second_log = tmp_path / "first.log", tmp_path / "second.log"
    process = study_process(tmp_path, first_log, extra)
    try:
        deadline = time.monotonic() + 60
        while done_count(folder.catalog_path) < 4:
            assert process.poll() is None, process.stdout.read()
            assert time.monotonic() < deadline, "no runs finished in 60 s"
            time.sleep(0.05)
        os.kill(process.pid, signal.SIGKILL)
        process.wait(timeout=10)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
        process.stdout.close()
    assert group_gone(process.pid), "worker processes outlived the killed study process"

    with Catalog(folder.catalog_path) as catalog:
        killed = catalog.runs()
    finished = {r.spec_hash: r for r in killed if r.status == "done"}
    assert 4 <= len(finished) < 12, "kill the study while it runs"
    for r in finished.values():
        summary = json.loads((folder.run_dir(r.spec_hash) / "summary.json").read_text())
        assert summary == r.outputs
        assert r.inputs["speed"] in logged_speeds(first_log)

    process = subprocess.run(
        [sys.executable, "-m", "tennis.study.cli", "run", str(tmp_path / "kill.toml"), "--out",
         str(tmp_path / "kill"), "--no-progress", "--runner", "serial", "--json"],
        env={**os.environ, "TENNIS_STUDY_FAKE": "sleep:0", "TENNIS_STUDY_FAKE_LOG": str(second_log)},
        capture_output=True, text=True, timeout=120,
    )
    assert process.returncode == 0, process.stderr
    report = json.loads(process.stdout)
    assert (report["total"], report["done"], report["skipped"]) == (12, 12, len(finished))

    with Catalog(folder.catalog_path) as catalog:
        rows = catalog.runs()
    assert [r.status for r in rows] == ["done"] * 12
    assert [r.attempts for r in rows] == [1] * 12  # every run recorded exactly once
    for r in rows:
        if r.spec_hash in finished:
            assert r == finished[r.spec_hash]  # untouched by the resume
        assert json.loads((folder.run_dir(r.spec_hash) / "summary.json").read_text()) == r.outputs
    resumed = logged_speeds(second_log)
    assert not set(resumed) & {r.inputs["speed"] for r in finished.values()}
    assert sorted(resumed) == sorted(r.inputs["speed"] for r in rows if r.spec_hash not in finished)
    assert not list(folder.root.glob("runs/*/.*.tmp"))
