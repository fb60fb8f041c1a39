"""The Studies tab: a string-bed map study (impact points over the bed, optionally several
speeds) of the form's shot, run by the study engine (tennis.study: catalog, resume) in a
worker process, on a local Dask cluster or serially; its map (an output over the bed) and
table, and the table as CSV. While it runs, the tab shows the finished runs and each working
run's progress (tennis.gui.study_runs).

Each study is a study folder ``DIR/studies/ID`` (the engine's own: catalog.sqlite and run
folders) plus ``study.toml``; the browser downloads its CSV by study id only.
"""

from __future__ import annotations

import json
import math
import multiprocessing as mp
from pathlib import Path

from nicegui import ui

from tennis.errors import SpecError
from tennis.io import atomic_write_text
from tennis.gui.history import RUN_ID, new_id
from tennis.gui.study_runs import marked_backend, running_runs
from tennis.gui.scene import BED_PX_PER_MM, bed_size, bed_svg, blank_source
from tennis.presets.ball import OUTER_RADIUS
from tennis.presets.strings import PATTERNS
from tennis.spec.racket import RACKET_PRESET_NAMES
from tennis.spec.racket_shot import parse_point
from tennis.results.keys import label
from tennis.spec.strings import StringBedSpec
from tennis.study.map import map_points, map_study_toml
from tennis.study.engine import study_run
from tennis.study.runner import DaskRunner, SerialRunner
from tennis.study.spec import study_from_toml
from tennis.study.catalog import Catalog
from tennis.study.folder import StudyFolder
from tennis.study.table import outputs_flat
from tennis.study.engine import study_plan
from tennis.study.backend import backend_from_env
from tennis.study.table import table_csv

#: the outputs a map shows
MAP_OUTPUTS = ("rebound_speed", "normal_cor", "rebound_spin", "contact_time_ms", "peak_force_n")
#: the study runners of the tab
RUNNERS = ("dask", "serial")


def study_toml(base: dict, points: list[tuple[float, float]], speeds: list[float],
               tensions: list[float] = (), rackets: list[str] = ()) -> str:
    """The study file: the form's shot (``base``, less ``at``) at every point, and every speed [m/s],
    tension [N] and racket preset given (more than one of an axis: that axis)."""
    axes = {"speed": [float(v) for v in speeds], "tension": [float(v) for v in tensions], "racket": list(rackets)}
    axes = {k: v for k, v in axes.items() if len(v) > 1}
    base = {k: v for k, v in base.items() if k not in ("at", "kind", *axes) and v is not None}
    base.update({k: v[0] for k, v in (("speed", speeds), ("tension", tensions), ("racket", rackets))
                 if len(v) == 1})
    text = map_study_toml(base, points, name="string-bed map of tennis gui")
    for key, values in axes.items():
        text += f"{key} = [" + ", ".join(json.dumps(v) for v in values) + "]\n"
    return text


def parse_points(text: str, spacing: float) -> list[tuple[float, float]]:
    """Impact points [m] of "x,y; x,y; ..." text, or the grid of ``spacing`` [m] over the bed when empty."""
    if text.strip():
        return [parse_point(p) for p in text.replace("\n", ";").split(";") if p.strip()]
    bed = StringBedSpec()
    return map_points(length=bed.length, width=bed.width, spacing=spacing, margin=0.0)


def parse_list(field: str, text: str, unit: str, example: str) -> list[float]:
    """Numbers of comma-separated text (empty: none)."""
    try:
        return [float(s) for s in (text or "").split(",") if s.strip()]
    except ValueError:
        raise SpecError(f"{field} = {text!r}: expected numbers in {unit} separated by commas, e.g. {example}") from None


def _study_work(folder: str, text: str, runner: str) -> None:
    """The worker process: run the study file ``text`` into ``folder``."""

    Path(folder, "study.toml").write_text(text)
    try:
        study = study_from_toml(text, origin="study.toml")
        study_run(study, folder, backend=marked_backend(folder), runner=DaskRunner() if runner == "dask" else SerialRunner(),
                  progress=False)
    except Exception as e:  # shown in the tab; the server goes on
        atomic_write_text(Path(folder, "error.txt"), f"{type(e).__name__}: {' '.join(str(e).split())}")


def catalog_state(folder: Path) -> tuple[dict[str, int], list[dict]]:
    """(status counts, one dict per run: at, speed and the map outputs) of a study folder."""

    f = StudyFolder(folder)
    if not f.exists():
        return {}, []
    with Catalog(f.catalog_path, readonly=True) as catalog:
        records = catalog.runs()
    counts = {s: sum(r.status == s for r in records) for s in ("done", "failed", "pending")}
    rows = []
    for r in records:
        flat = outputs_flat(r.outputs)
        rows.append({"at": r.inputs.get("at"), "speed": r.inputs.get("speed"), "tension": r.inputs.get("tension"),
                     "racket": r.inputs.get("racket"), "status": r.status,
                     **{k: flat.get(k) for k in MAP_OUTPUTS}})
    return counts, rows


def map_svg(rows: list[dict], output: str, pattern: str) -> str:
    """The bed drawing with a disc per finished point, coloured blue (lowest) to red (highest) by ``output``
    (of the first run at each point: the first speed, tension and racket)."""
    bed = StringBedSpec()
    a, b = bed.length / 2, bed.width / 2
    svg = [bed_svg(a, b, None, OUTER_RADIUS, *PATTERNS[pattern])]
    first: dict[str, dict] = {}  # several speeds, tensions or rackets: the map shows the first run at each point
    for r in rows:
        first.setdefault(r["at"], r)
    done = [(parse_point(r["at"]), r[output]) for r in first.values() if isinstance(r.get(output), (int, float))
            and math.isfinite(r[output])]
    if not done:
        return svg[0]
    lo, hi = min(v for _, v in done), max(v for _, v in done)
    w, h = bed_size(a, b)
    s = BED_PX_PER_MM * 1e3
    for (x, y), v in done:
        t = 0.5 if hi == lo else (v - lo) / (hi - lo)
        colour = f"rgb({round(255 * t)},60,{round(255 * (1 - t))})"
        px, py = w / 2 + s * x, h / 2 - s * y
        svg.append(f'<circle cx="{px:.1f}" cy="{py:.1f}" r="12" fill="{colour}" data-value="{v:.6g}"/>'
                   f'<text x="{px:.1f}" y="{py + 26:.1f}" font-size="11" text-anchor="middle">{v:.4g}</text>')
    return "".join(svg)


class Studies:
    """The Studies tab of one page; each study runs in a spawned process."""

    processes: dict[str, mp.Process] = {}

    def __init__(self, root: Path, form):
        self.root, self.form = root / "studies", form
        self.root.mkdir(parents=True, exist_ok=True)
        self.current: str | None = None

    def folder(self, study_id: str) -> Path | None:
        if not isinstance(study_id, str) or not RUN_ID.match(study_id):
            return None
        f = self.root / study_id
        return f if f.is_dir() else None

    def build(self) -> None:
        ui.label("a string-bed map: the Shot tab's shot at every impact point (and speed)")
        self.points = ui.input("impact points x,y; x,y; ... [m] (empty: the grid)").classes("w-96").props(
            "data-testid=study-points")
        self.spacing = ui.number("grid spacing [m]", value=0.06).classes("w-96")
        self.speeds = ui.input("speeds [m/s], comma-separated (empty: the Shot tab's)").classes("w-96")
        self.tensions = ui.input("tensions [N], comma-separated (empty: the Strings tab's)").classes("w-96").props(
            "data-testid=study-tensions")
        self.rackets = ui.select(list(RACKET_PRESET_NAMES), multiple=True, value=[],
                                 label="racket presets (free, handle-clamped, hand mounts; empty: the Racket tab's)"
                                 ).classes("w-96")
        self.runner = ui.select(list(RUNNERS), value="dask", label="runner").classes("w-96").props(
            "data-testid=study-runner")
        self.output = ui.select({k: label(k) for k in MAP_OUTPUTS}, value="rebound_speed", label="map of",
                                on_change=lambda: self.tick(force=True)).classes("w-96")
        ui.button("Run study", on_click=self.start).props("data-testid=study-run")
        self.message = ui.label("").classes("text-negative").props("data-testid=study-message")
        self.status = ui.label("").props("data-testid=study-status")
        self.bar = ui.linear_progress(value=0.0, show_value=False).props("data-testid=study-progress")
        w, h = bed_size(StringBedSpec().length / 2, StringBedSpec().width / 2)
        self.view = ui.interactive_image(blank_source(w, h), size=(w, h)).props("data-testid=study-map").style(
            f"width:{w}px")
        heads = {"at": "impact point x, y [m]", "speed": "speed [m/s]", "tension": "tension", "racket": "racket",
                 "status": "status", **{k: label(k) for k in MAP_OUTPUTS}}
        self.table = ui.table(columns=[{"name": k, "label": t, "field": k} for k, t in heads.items()],
                              rows=[]).props("dense data-testid=study-table")
        self.link = ui.column()
        self.shown = None

    async def start(self) -> None:
        self.message.text = ""
        inputs, _ = await self.form.run_inputs()  # the racket fitted to the Racket tab's targets, if any
        if inputs is None:
            self.message.text = "fix the marked field first: no study started"
            return
        if "swing" in inputs:
            self.message.text = "a string-bed map takes a racket-frame shot (Shot tab: shot given in racket frame)"
            return
        try:
            points = parse_points(self.points.value or "", float(self.spacing.value or 0.06))
            speeds = parse_list("speeds", self.speeds.value, "m/s", "20,30") or [inputs["speed"]]
            tensions = parse_list("tensions", self.tensions.value, "N", "220,260")
            rackets = list(self.rackets.value or [])
            text = study_toml(inputs, points, speeds, tensions, rackets)
            study_plan(study_from_toml(text, origin="study"), backend_from_env())  # every point checked first
        except SpecError as e:  # StudyError too
            self.message.text = " ".join(str(e).split())
            return
        study_id = new_id()
        folder = self.root / study_id
        folder.mkdir(parents=True)
        # not a daemon: a Dask runner starts worker processes of its own
        p = mp.get_context("spawn").Process(target=_study_work, args=(str(folder), text, self.runner.value))
        p.start()
        self.processes[study_id] = p
        self.current = study_id
        self.total = len(points) * len(speeds) * max(1, len(tensions)) * max(1, len(rackets))

    def tick(self, force: bool = False) -> None:
        if self.current is None:
            return
        folder = self.root / self.current
        counts, rows = catalog_state(folder)
        p = self.processes.get(self.current)
        alive = p is not None and p.is_alive()
        done = counts.get("done", 0) + counts.get("failed", 0)
        error = folder / "error.txt"
        state = "running" if alive else ("failed" if error.is_file() or not done else "finished")
        working = running_runs(folder) if alive else []
        now = (f", {len(working)} running (" + ", ".join(f"{100 * r['fraction']:.0f} %" for r in working) + ")"
               if working else "")
        self.status.text = f"study {self.current[:6]} {state}: {done} of {self.total} runs done{now}"
        self.bar.value = (done + sum(r["fraction"] for r in working)) / max(1, self.total)
        self.message.text = error.read_text() if error.is_file() else ""
        if (done, alive, self.output.value) != self.shown or force:
            self.shown = (done, alive, self.output.value)
            self.view.content = map_svg(rows, self.output.value, self.form.values()["pattern"])
            self.table.rows = [{k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()} for r in rows]
            self.table.update()
            self.link.clear()
            if not alive and rows:
                with self.link:
                    ui.link("table CSV", f"/download/study/{self.current}/table.csv").props(
                        "data-testid=study-csv")


def csv_of(folder: Path) -> str:

    with Catalog(StudyFolder(folder).catalog_path, readonly=True) as catalog:
        return table_csv(catalog)

