"""Every example in docs/study.md runs, in order, in one folder, and its shown output matches.

Blocks: `<!-- file: NAME -->` before a block writes it to NAME; ```console blocks are
commands (`$ ...`) each followed by the output it must show (in order, `...` matching
anything; an expected "tennis study: error:" line means exit status 2, otherwise 0);
```python blocks are executed. ```text blocks are illustrations, not examples.
`tennis study` runs as `python -m tennis.study.cli`, `dask` as `python -m dask`; port
8786 becomes a free loopback port. The fake simulator stands in for the solver (the
quick start also runs on the real one, marked `core`), and dask_jobqueue's SLURMCluster
is replaced by a LocalCluster after its job script is rendered (there is no SLURM in CI).
"""

from __future__ import annotations

import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import textwrap
import time
import types
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parents[2] / "docs" / "study.md"
EXAMPLE_LANGS = {"console", "python", "toml", ""}


def doc_blocks(text: str) -> list[dict]:
    """[{lang, code, file, line}] of every fenced block, in order."""
    blocks, lines, i, pending_file = [], text.splitlines(), 0, None
    while i < len(lines):
        line = lines[i]
        directive = re.fullmatch(r"<!-- file: (\S+) -->", line.strip())
        if directive:
            pending_file = directive.group(1)
        elif line.startswith("```"):
            lang, start, body = line[3:].strip(), i + 1, []
            i += 1
            while not lines[i].startswith("```"):
                body.append(lines[i])
                i += 1
            blocks.append({"lang": lang, "code": "\n".join(body) + "\n", "file": pending_file, "line": start})
            pending_file = None
        i += 1
    return blocks


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def console_commands(code: str) -> list[tuple[str, list[str]]]:
    commands = []
    for line in code.splitlines():
        if line.startswith("$ "):
            commands.append((line[2:], []))
        elif line.strip():
            commands[-1][1].append(line)
    return commands


def run_console(block: dict, cwd: Path, port: int) -> None:
    commands = console_commands(block["code"].replace("8786", str(port)))
    script = [
        f"PY={shlex.quote(sys.executable)}",
        'tennis() { if [ "$1" = study ]; then shift; "$PY" -m tennis.study.cli "$@"; '
        'else echo "only tennis study here" >&2; return 2; fi; }',
        'dask() { "$PY" -m dask "$@"; }',
    ]
    for n, (command, _) in enumerate(commands):
        if command.endswith("&"):
            script.append(f"{command[:-1].strip()} > background-{n}.log 2>&1 &")
        else:
            script += [f"echo '@@start {n}'", f"{command} 2>&1", f"echo \"@@end {n} $?\""]
    process = subprocess.Popen(["bash", "-c", "\n".join(script)], cwd=cwd, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        out, _ = process.communicate(timeout=180)
    finally:
        for sig in (signal.SIGTERM, signal.SIGKILL):
            try:
                os.killpg(process.pid, sig)  # the background scheduler and workers
            except ProcessLookupError:
                break
            time.sleep(2.0)
    for n, (command, expected) in enumerate(commands):
        if command.endswith("&"):
            continue
        match = re.search(rf"@@start {n}\n(.*?)@@end {n} (\d+)\n", out, re.S)
        assert match, f"docs/study.md:{block['line']}: `{command}` did not finish:\n{out}"
        shown, code = match.group(1).splitlines(), int(match.group(2))
        want_error = any(line.startswith("tennis study: error:") for line in expected)
        where = f"docs/study.md:{block['line']}: `{command}`"
        assert code == (2 if want_error else 0), f"{where} exited {code}:\n{match.group(1)}"
        remaining = iter(shown)
        for line in expected:
            pattern = re.compile(".*".join(re.escape(part) for part in line.split("...")))
            assert any(pattern.fullmatch(got.rstrip()) for got in remaining), (
                f"{where}: expected line {line!r} not in the output:\n{match.group(1)}"
            )


def slurm_standin() -> types.ModuleType:
    """dask_jobqueue with SLURMCluster = a LocalCluster, after rendering the real job script."""
    from distributed import LocalCluster

    class SLURMCluster(LocalCluster):
        def __init__(self, *, cores, processes, memory, walltime, job_script_prologue=(), **job_kwargs):
            try:
                from dask_jobqueue.slurm import SLURMJob
            except ImportError:
                pass
            else:
                script = SLURMJob(scheduler="tcp://127.0.0.1:8786", name="docs", cores=cores, processes=processes,
                                  memory=memory, walltime=walltime, job_script_prologue=list(job_script_prologue),
                                  **job_kwargs).job_script()
                assert "export RAYON_NUM_THREADS=1" in script and "--nthreads 1" in script
            self.processes_per_job = processes
            super().__init__(n_workers=0, threads_per_worker=1, processes=True, host="127.0.0.1",
                             dashboard_address=None, env={"RAYON_NUM_THREADS": "1"})

        def scale(self, n=None, jobs=0, **kwargs):
            return super().scale(n if n is not None else jobs * self.processes_per_job)

    module = types.ModuleType("dask_jobqueue")
    module.SLURMCluster = SLURMCluster
    return module


def run_python(block: dict, monkeypatch) -> None:
    if "dask_jobqueue" in block["code"]:
        monkeypatch.setitem(sys.modules, "dask_jobqueue", slurm_standin())
    code = compile(textwrap.dedent(block["code"]), f"docs/study.md:{block['line']}", "exec")
    exec(code, {"__name__": "docs_example"})


def run_blocks(blocks, cwd: Path, monkeypatch) -> None:
    monkeypatch.chdir(cwd)
    port = free_port()
    for block in blocks:
        if block["file"]:
            (cwd / block["file"]).write_text(block["code"])
        elif block["lang"] == "console":
            run_console(block, cwd, port)
        elif block["lang"] == "python":
            run_python(block, monkeypatch)
        else:
            raise AssertionError(f"docs/study.md:{block['line']}: a {block['lang'] or 'plain'} block without "
                                 "<!-- file: NAME --> is not run; mark illustrations ```text")


def examples() -> list[dict]:
    return [b for b in doc_blocks(DOC.read_text()) if b["lang"] != "text"]


def test_every_block_is_an_example_or_marked_text():
    for block in doc_blocks(DOC.read_text()):
        assert block["lang"] in EXAMPLE_LANGS | {"text"}, f"docs/study.md:{block['line']}: ```{block['lang']}"


@pytest.mark.dask
def test_docs_examples(tmp_path, fake_env, monkeypatch):
    pytest.importorskip("scipy")
    pytest.importorskip("matplotlib")
    run_blocks(examples(), tmp_path, monkeypatch)
    assert (tmp_path / "speed" / "plots" / "cor-vs-speed.png").is_file()


@pytest.mark.core
@pytest.mark.dask
def test_docs_quick_start_on_the_real_solver(tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    monkeypatch.delenv("TENNIS_STUDY_FAKE", raising=False)
    blocks = examples()
    quick = blocks[: next(i for i, b in enumerate(blocks) if b["lang"] == "console") + 1]
    run_blocks(quick, tmp_path, monkeypatch)
