"""The Racket tab's part of the form (tennis.gui.pages.Form): the frame fields refilled from a
picked preset, the mass properties and the fit to targets (tennis.gui.racket_tab) computed in a
worker process off the event loop, only the latest change's answer shown, the racket of a run,
the lowest modes on demand, and pictures of the free racket's first mode of each kind
(tennis.racket.mode_pictures), redrawn when the racket changes in a worker process of their
own (``picture_pool``), so that they never hold up the mass properties.
"""

from __future__ import annotations

import asyncio
import contextlib
import multiprocessing as mp
import time
from concurrent.futures import ProcessPoolExecutor

from nicegui import background_tasks, run, ui

from tennis.errors import SpecError
from tennis.gui.racket_tab import (FRAME_FIELDS, LEAD_CLOCK, LEAD_MASS, TARGET_FIELDS, check_racket, figures_key, fit_text, lead_fields, lead_values,
                                   preset_values, property_rows, racket_figures, racket_table, racket_targets,
                                   refuse_unreached)
from tennis.racket.modal import modal_analysis
from tennis.racket.mode_pictures import first_of_each_kind, mode_pictures
from tennis.racket.report import racket_report
from tennis.spec.racket import racket_from_dict, racket_preset
from tennis.spec.racket_shot import FRAME_MOUNTS

#: what each mount without the frame holds, as the Racket tab's note says it
MOUNT_HOLDS = {"head-clamped": "holds the string-bed's frame rigid", "stringbed": "holds the strings' ends, with no frame"}

#: the modes listed per mount on the Racket tab
MODE_COUNT = 4
#: the free racket's modes searched for the first of each kind drawn (bending, in-plane bending, hoop, torsion)
PICTURED_MODES = 8
#: a new lead strip row's clock position [h] and mass [kg]
NEW_STRIP = (12.0, 0.0)
#: seconds a racket change waits before its pictures are drawn (a newer change within it wins)
PICTURE_DELAY = 0.3

#: the Racket tab's groups of fields (its lead strips: tennis.gui.racket_form)
RACKET_GROUPS = {"Preset and frame": ("mount", "racket", *(key for key, *_ in FRAME_FIELDS)),
                 "Lead tape, grip and dampener": ("grip_mass", "dampener_mass"),
                 "Design by targets": tuple(key for key, *_ in TARGET_FIELDS)}


@contextlib.contextmanager
def group(title: str):
    """A card with a title: one group of a tab's fields."""
    with ui.card().classes("q-pa-md").props(f'data-group="{title}"'):
        ui.label(title).classes("text-subtitle1 text-bold")
        yield

_PICTURES: list[ProcessPoolExecutor] = []


def picture_pool() -> ProcessPoolExecutor:
    """The one worker process that draws the mode pictures (some seconds each): apart from NiceGUI's pool,
    so that the mass properties of the next change never wait behind a drawing."""
    if not _PICTURES:
        _PICTURES.append(ProcessPoolExecutor(max_workers=1, mp_context=mp.get_context("spawn")))
    return _PICTURES[0]


def close_picture_pool() -> None:
    """Stop the pictures' worker (the server's shutdown): a waiting drawing is dropped."""
    while _PICTURES:
        _PICTURES.pop().shutdown(wait=False, cancel_futures=True)


def racket_mode_pictures(table: dict) -> list[dict]:
    """name, frequency [Hz], title and SVG of the first mode of each kind of the free racket ``table``
    (of its PICTURED_MODES lowest). Run in a worker process."""
    ms = modal_analysis(racket_from_dict(table), mount="free", count=PICTURED_MODES)
    return [{"name": p.name, "frequency": p.frequency, "title": p.title, "svg": p.svg}
            for p in mode_pictures(ms, first_of_each_kind(ms))]


def racket_modes(table: dict) -> dict[str, list[tuple[float, str]]]:
    """(frequency [Hz], kind) of the lowest modes of each mount of the racket ``table`` (racket_report)."""

    report, _ = racket_report(racket_from_dict(table), modes=MODE_COUNT)
    return {mount: list(zip(m["frequency_hz"], m["kind"])) for mount, m in report["modes"].items()}


class RacketForm:
    """The Racket tab's methods of the form; the form holds inputs, values(), validate(), general,
    props_table, fit_label, modes_label, modes_spinner, racket_cache, racket_asked, refilling,
    props_seconds, pictures_row, pictures_label, pictures_cache, pictures_asked and pictures_seconds."""

    def build_racket(self, of: dict) -> None:
        """The Racket tab in groups (RACKET_GROUPS; ``of``: field -> (label, kind, choices), the form's
        FIELDS): preset and frame, lead tape, grip and dampener beside the mass properties and the targets,
        the modes below."""
        with ui.row().classes("items-start w-full"):
            with ui.column():
                with group("Preset and frame"):
                    for key in RACKET_GROUPS["Preset and frame"]:
                        self.field(key, *of[key])
                    self.mount_note = ui.label("").classes("text-caption text-warning w-96").props(
                        "data-testid=mount-note")
                    self.show_mount_note()
                    self.pattern_label = ui.label("").classes("w-96").props("data-testid=racket-pattern")
                    self.show_pattern()
                with group("Lead tape, grip and dampener"):
                    self.build_lead()
                    for key in RACKET_GROUPS["Lead tape, grip and dampener"]:
                        self.field(key, *of[key])
            with ui.column():
                with group("Mass properties"):
                    ui.label("the unstrung frame with its extra masses; fitted when targets are given").classes(
                        "text-caption w-96")
                    self.props_table = ui.table(columns=[{"name": c, "label": c, "field": c}
                                                         for c in ("quantity", "value", "unit")],
                                                rows=[]).props("dense data-testid=props")
                with group("Design by targets"):
                    ui.label("give any targets: the frame's part masses, butt cap and bumper (and its stiffness "
                             "for a frequency) are fitted to them; the lead, grip and dampener stay").classes(
                        "text-caption w-96")
                    for key in RACKET_GROUPS["Design by targets"]:
                        self.field(key, *of[key])
                    self.fit_label = ui.label("").classes("w-96").props("data-testid=racket-fit")
        background_tasks.create(self.update_properties(), name="racket properties")
        with group("Modes"):
            with ui.row().classes("items-center"):
                ui.button("modes", on_click=self.modes).props("data-testid=modes")
                ui.label("the lowest modes of each mount (some seconds)")
                self.modes_spinner = ui.spinner(size="2em")
                self.modes_spinner.visible = False
            self.modes_label = ui.column().props("data-testid=mode-list")
            self.pictures_label = ui.label("").props("data-testid=mode-pictures-note")
            self.pictures_row = ui.row().props("data-testid=mode-pictures")
        background_tasks.create(self.update_mode_pictures(), name="racket mode pictures")

    def show_mount_note(self) -> None:
        """Say, on a mount without the frame (head-clamped, stringbed), that the tab's racket does not enter
        the run."""
        mount = self.values().get("mount")
        held = MOUNT_HOLDS.get(mount)
        self.mount_note.text = ("" if held is None else
                                f"the {mount} mount {held}: this tab's racket (frame, lead, grip, dampener, "
                                "targets) does not enter the run; pick the free, handle-clamped or hand mount "
                                "to use it")

    def build_lead(self) -> None:
        """The lead tape strip rows (the preset's, refilled with it) and the button that adds one."""
        ui.label("lead tape strips on the hoop (clock position: 12 = tip, 3 = +x)").classes("mt-2")
        self.lead_column = ui.column().props("data-testid=lead-strips")
        self.lead_next, self.lead_rows = 0, {}
        ui.button("add strip", on_click=self.add_strip).props("data-testid=lead-add")
        self.refill_lead(self.inputs["racket"].value)

    def refill_lead(self, name: str) -> None:
        """The strip rows of the preset ``name``'s lead, in place of the tab's."""
        for n in list(self.lead_rows):
            self.drop_row(n)
        values = lead_values(racket_preset(name).lead)
        for clock, mass in lead_fields(values):
            self.add_row(values[clock], values[mass])

    def add_row(self, clock: float, mass: float) -> None:
        n, self.lead_next = self.lead_next, self.lead_next + 1
        with self.lead_column, ui.row().classes("items-start").props(f"data-strip={n}") as row:
            for key, label, value in ((f"{LEAD_CLOCK}{n}", "clock position [h]", clock),
                                      (f"{LEAD_MASS}{n}", "mass [kg]", mass)):
                with ui.element("div").props(f"data-field={key}"):
                    e = ui.number(label=label, value=value, on_change=self._changed)
                e.without_auto_validation().props("bottom-slots").classes("w-48")
                self.inputs[key] = e
            ui.button("remove", on_click=lambda: self.remove_strip(n)).props(f"flat data-testid=lead-remove-{n}")
        self.lead_rows[n] = row

    def drop_row(self, n: int) -> None:
        for key in (f"{LEAD_CLOCK}{n}", f"{LEAD_MASS}{n}"):
            self.inputs.pop(key, None)
        self.lead_rows.pop(n).delete()

    async def add_strip(self) -> None:
        """A new strip row (NEW_STRIP); editing its clock position moves it."""
        self.add_row(*NEW_STRIP)
        await self.racket_changed()

    async def remove_strip(self, n: int) -> None:
        self.drop_row(n)
        await self.racket_changed()

    async def racket_changed(self) -> None:
        """A racket field changed: the messages, the mode pictures and the mass properties."""
        self.validate()
        background_tasks.create(self.update_mode_pictures(), name="racket mode pictures")
        await self.update_properties()

    def refill_racket(self, name: str) -> None:
        """The frame fields and lead strips of the newly picked preset."""
        self.refilling = True
        try:
            for key, value in preset_values(name).items():
                if key in self.inputs:
                    self.inputs[key].value = value
            if getattr(self, "lead_rows", None) is not None:
                self.refill_lead(name)
        finally:
            self.refilling = False

    async def modes(self) -> None:
        """The racket's lowest modes per mount, in a worker process."""
        self.modes_label.clear()
        try:
            check_racket(self.values())
            table = (await self.racket_figures(self.values()))["table"]  # fitted to the targets, if any
        except SpecError as e:
            with self.modes_label:
                ui.label(str(e)).classes("text-negative")
            return
        self.modes_spinner.visible = True
        try:
            modes = await run.cpu_bound(racket_modes, table)
        finally:
            self.modes_spinner.visible = False
        with self.modes_label:
            for mount, ms in modes.items():
                ui.label(f"{mount}: " + ", ".join(f"{f:.0f} Hz {kind}" for f, kind in ms))

    async def update_mode_pictures(self) -> None:
        """The pictures of the tab's racket's modes (fitted to its targets), drawn in a worker process; a
        change within PICTURE_DELAY of the next is skipped, and only the latest change's answer is shown."""
        if getattr(self, "pictures_row", None) is None:
            return
        self.pictures_asked += 1
        asked, started = self.pictures_asked, time.perf_counter()
        await asyncio.sleep(PICTURE_DELAY)
        if asked != self.pictures_asked:
            return
        try:
            v = self.values()
            check_racket(v)
            figures = await self.racket_figures(v)
            refuse_unreached(figures)
        except (SpecError, TypeError):
            if asked == self.pictures_asked:  # the message is on its field (validate) or under the table
                self.pictures_row.clear()
                self.pictures_label.text = "mode pictures: fix the racket's fields first"
            return
        key = figures_key(figures["table"], {})
        if key not in self.pictures_cache:
            self.pictures_label.text = "drawing the modes ..."
            pictures = await asyncio.get_running_loop().run_in_executor(picture_pool(), racket_mode_pictures,
                                                                        figures["table"])
            self.pictures_cache[key] = pictures
        if asked != self.pictures_asked:
            return
        self.pictures_seconds = time.perf_counter() - started
        self.pictures_row.clear()
        with self.pictures_row:
            for p in self.pictures_cache[key]:
                ui.html(p["svg"], sanitize=False).props(
                    f'data-testid=mode-picture data-frequency={p["frequency"]:.1f}').style("width:300px")
        self.pictures_label.text = ("free racket, the first mode of each kind: undeformed in grey, the shape "
                                    "scaled to show it in colour")

    async def racket_figures(self, v: dict) -> dict:
        """racket_figures of the fields ``v`` (cached; computed in a worker process). SpecError for a bad
        field."""
        table, targets = racket_table(v), racket_targets(v)
        key = figures_key(table, targets)
        if key not in self.racket_cache:
            self.racket_cache[key] = await run.cpu_bound(racket_figures, table, targets)
        return self.racket_cache[key]

    async def update_properties(self) -> None:
        """The mass properties of the tab's racket (fitted to its targets), off the event loop; only the
        latest change's answer is shown."""
        if self.props_table is None:
            return
        self.racket_asked += 1
        asked, started = self.racket_asked, time.perf_counter()
        try:
            v = self.values()
            check_racket(v)
            if racket_targets(v) and figures_key(racket_table(v), racket_targets(v)) not in self.racket_cache:
                self.fit_label.text = "fitting the racket to the targets ..."
            figures = await self.racket_figures(v)
        except (SpecError, TypeError):
            return  # the message is on its field (validate)
        if asked != self.racket_asked:
            return
        self.props_seconds = time.perf_counter() - started
        self.props_table.rows = property_rows(figures["props"])
        self.props_table.update()
        self.fit_label.text = fit_text(figures["fit"])

    async def run_inputs(self) -> tuple[dict | None, dict | None]:
        """(the spec dict of a run of the form: validate's, its racket fitted to the targets; the racket's
        mass properties) on frame mounts, (inputs, None) on the others; (None, None), with the message
        shown, when a field is bad or the targets were not reached."""
        inputs = self.validate()
        if inputs is None or inputs["mount"] not in FRAME_MOUNTS:
            return inputs, None
        v = self.values()
        try:
            figures = await self.racket_figures(v)
            refuse_unreached(figures)
        except SpecError as e:
            if self.general is not None:
                self.general.text = f"Racket tab: {e}"
            return None, None
        if figures["fit"] is not None:
            inputs["racket"] = figures["table"]
        return inputs, figures["props"]
