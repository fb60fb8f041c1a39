"""The server: one page of tabs (Racket, Strings, Ball, Shot, Run, Results, Studies, Export) and the
downloads, served by run id from the app's own folder only (the browser never names a path).

``serve(host, port, out)`` runs it (``tennis gui``); the FE runs go to worker processes
(tennis.gui.worker), their results to the run history (tennis.gui.history).
"""

from __future__ import annotations

import time
from pathlib import Path

from fastapi import HTTPException
from fastapi.responses import FileResponse, Response
from nicegui import app, run, ui

from tennis.gui.history import DOWNLOADS, History, new_id
from tennis.gui.pages import TABS, Form
from tennis.gui.racket_form import close_picture_pool
from tennis.gui.racket_tab import racket_rows
from tennis.gui.swing_tab import court_svg, flight_start, landing_text
from tennis.gui.recorded import EXPORTS, NoExport, make_export
from tennis.gui.scene import SUMMARY_ROWS, draw, force_chart_options, frame_snapshot, show_frame, time_text
from tennis.gui.studies import Studies, csv_of
from tennis.study.folder import StudyFolder
from tennis.gui.worker import Runner
from tennis.results.keys import label
from tennis.results.table import cell, value_at

#: how often the page and the queue are brought up to date [s]
POLL_INTERVAL = 0.2
#: the time between two frames of the 3-D view's play button [s]
PLAY_INTERVAL = 0.1


def _label(meta: dict) -> str:
    return f"{meta['id'][:6]} {meta['label']} ({meta['status']})"


def _summary_rows(summaries: dict[str, dict]) -> list[dict]:
    rows = []
    for key in SUMMARY_ROWS:
        values = {name: value_at(s, key) for name, s in summaries.items()}
        if all(v is None for v in values.values()):
            continue
        rows.append({"quantity": label(key), **{n: cell(v) for n, v in values.items()}})
    return rows


def create(out: str | Path, *, slots: int | None = None) -> tuple[History, Runner]:
    """Register the page and the download route for the history under ``out``."""
    history = History(out)
    history.mark_interrupted()
    runner = Runner(history, slots=slots)
    app.timer(POLL_INTERVAL, runner.poll)
    app.on_shutdown(runner.shutdown)
    app.on_shutdown(close_picture_pool)

    @app.get("/download/{run_id}/{name}")
    async def download(run_id: str, name: str):
        folder = history.folder(run_id)
        if folder is None or name not in DOWNLOADS and name not in EXPORTS:
            raise HTTPException(status_code=404, detail="no such run or file")
        if name in EXPORTS:  # made from the stored run on the first request, in a worker process
            try:
                path = await run.cpu_bound(make_export, str(folder), name)
            except NoExport as e:
                raise HTTPException(status_code=404, detail=str(e)) from None
            except Exception as e:  # noqa: BLE001 - a spec the export refuses: said, the server goes on
                raise HTTPException(status_code=409, detail=f"{name}: {' '.join(str(e).split())}") from None
            return FileResponse(path, media_type=EXPORTS[name], filename=f"{run_id}_{name}")
        if not (folder / name).is_file():
            raise HTTPException(status_code=404, detail="no such run or file")
        return FileResponse(folder / name, media_type=DOWNLOADS[name], filename=f"{run_id}_{name}")

    @app.get("/download/study/{study_id}/table.csv")
    def study_csv(study_id: str):
        folder = Studies(history.root, None).folder(study_id)
        if folder is None or not StudyFolder(folder).exists():
            raise HTTPException(status_code=404, detail="no such study")
        return Response(csv_of(folder), media_type="text/csv",
                        headers={"Content-Disposition": f'attachment; filename="{study_id}_table.csv"'})

    @ui.page("/")
    def page():
        form = Form()
        state = {"current": None, "shown": None, "frames": {}, "clouds": {}}
        ui.label("tennis-fe design tool").classes("text-h5")
        with ui.tabs() as tabs:
            for name in (*TABS, "Run", "Results", "Studies", "Export"):
                ui.tab(name)
        with ui.tab_panels(tabs, value="Shot").classes("w-full"):
            for name in TABS:
                with ui.tab_panel(name):
                    form.build_tab(name)
            with ui.tab_panel("Run"):
                form.general = ui.label("").classes("text-negative").props("data-testid=form-error")
                with ui.row():
                    ui.button("Run", on_click=lambda: start()).props("data-testid=run")
                    ui.button("Cancel", on_click=lambda: cancel()).props("data-testid=cancel flat")
                estimate_label = ui.label("").props("data-testid=estimate")
                status = ui.label("no run yet").props("data-testid=status")
                bar = ui.linear_progress(value=0.0, show_value=False).props("data-testid=progress")
                queue_label = ui.label("").props("data-testid=queue")
            with ui.tab_panel("Results"):
                with ui.row():
                    pick_a = ui.select({}, label="run", on_change=lambda: show()).classes("w-96").props(
                        "data-testid=pick-a")
                    pick_b = ui.select({}, label="compare with", clearable=True, on_change=lambda: show()).classes(
                        "w-96").props("data-testid=pick-b")
                diagnosis = ui.label("").classes("text-negative").props("data-testid=diagnosis")
                with ui.row().classes("items-start w-full no-wrap"):
                    with ui.column():  # the numbers first, beside the 3-D view
                        table = ui.table(columns=[], rows=[]).props("dense data-testid=summary")
                        racket_table = ui.table(columns=[], rows=[]).props("dense data-testid=run-racket")
                    with ui.column():
                        ui.label("ball and strings, racket frame (drag to turn, scroll to zoom)").classes(
                            "text-caption")
                        view = ui.scene(width=560, height=400, grid=False, background_color="#ffffff").props(
                            "data-testid=view")
                        with ui.row().classes("items-center") as player:
                            play = ui.button("play", on_click=lambda: toggle_play()).props("data-testid=play")
                            slider = ui.slider(min=0, max=1, step=1, value=0,
                                               on_change=lambda e: to_frame(e.value)).classes("w-64").props(
                                "data-testid=time-slider")
                            time_label = ui.label("").props("data-testid=time")
                landing_label = ui.label("").props("data-testid=landing")
                court = ui.html("", sanitize=False).props("data-testid=court")  # our own SVG
                chart = ui.echart(force_chart_options({})).classes("w-full h-64").props("data-testid=chart")
                deflection = ui.echart(force_chart_options({})).classes("w-full h-64").props(
                    "data-testid=deflection")
                player.visible = False
                player_timer = ui.timer(PLAY_INTERVAL, lambda: step(), active=False)
            with ui.tab_panel("Studies"):
                studies = Studies(history.root, form)
                studies.build()
            with ui.tab_panel("Export"):
                ui.label("the selected run (Results): its shot as TOML runs unchanged with `tennis run FILE`; "
                         "the ParaView series (a zip of impact.pvd and its VTU files), the animation and the "
                         "LS-DYNA deck are made on the first click (some seconds)").classes("w-full")
                links = ui.column().classes("w-full").props("data-testid=exports")

        def refresh_history():
            runs = history.all()
            options = {m["id"]: _label(m) for m in runs}
            for pick in (pick_a, pick_b):
                if pick.options != options:
                    pick.options = options
                    pick.update()
            return runs

        async def start():
            inputs, racket_props = await form.run_inputs()
            if inputs is None:
                ui.notify("fix the marked field first: no run started", type="warning")
                return
            estimate_label.text = form.estimate_text(inputs)
            run_id = new_id()
            start_xyz = flight_start(form.values()) if "swing" in inputs else None
            ball = ",".join(f"{c:g}" for c in inputs["swing"]["ball_velocity"]) if start_xyz else ""
            label = (f"swing, ball {ball} m/s at {inputs['at'][0]:g},{inputs['at'][1]:g} m"
                     if start_xyz else
                     f"{inputs['speed']:g} m/s {inputs['angle']:g} deg at {inputs['at'][0]:g},{inputs['at'][1]:g} m")
            history.create(run_id, label, inputs, racket_properties=racket_props, flight_start=start_xyz)
            runner.submit(run_id, inputs, flight_start=start_xyz)
            state["current"] = run_id
            state["clicked"] = time.time()
            refresh_history()

        def cancel():
            if state["current"] is not None:
                runner.cancel(state["current"])

        def show():
            run_a, run_b = pick_a.value, pick_b.value
            metas = {r: history.meta(r) for r in (run_a, run_b) if r}
            metas = {r: m for r, m in metas.items() if m is not None}
            done = {r: m for r, m in metas.items() if m.get("summary")}
            diagnosis.text = " ".join(f"{r[:6]}: {m['error']}" for r, m in metas.items() if m.get("error"))
            names = {r: f"{r[:6]}" for r in done}
            table.columns = [{"name": "quantity", "label": "quantity", "field": "quantity", "align": "left"},
                             *({"name": names[r], "label": names[r], "field": names[r]} for r in done)]
            table.rows = _summary_rows({names[r]: m["summary"] for r, m in done.items()})
            table.update()
            show_rackets(metas)
            flight = (metas.get(run_a) or {}).get("flight")
            landing_label.text = f"{run_a[:6]}: {landing_text(flight)}" if flight else (
                "" if run_a not in done else "where the ball lands: for a court-frame swing (Shot tab)")
            court.content = court_svg(flight) if flight else ""
            curves = {names[r]: history.curves(r) for r in done}
            chart.options.clear()
            chart.options.update(force_chart_options(curves))
            chart.update()
            deflection.options.clear()
            deflection.options.update(force_chart_options(curves, "bed_deflection", 1e3, "bed deflection [mm]"))
            deflection.update()
            if run_a in done and state["shown"] != run_a:
                show_run(run_a, curves[names[run_a]])
            links.clear()
            if run_a in metas:
                exports = tuple(EXPORTS) if run_a in done and state["frames"] else ()
                with links:
                    for name in ("shot.toml", "result.json", "history.csv", *exports):
                        ui.link(f"{name} of run {run_a[:6]}", f"/download/{run_a}/{name}").props(
                            f"data-testid=download-{name.split('.')[1]}")

        def show_rackets(metas):
            """The mass properties of each shown run's racket (frame mounts)."""
            props = {r[:6]: m["racket_properties"] for r, m in metas.items() if m.get("racket_properties")}
            racket_table.columns = [{"name": "quantity", "label": "racket", "field": "quantity", "align": "left"},
                                    *({"name": n, "label": n, "field": n} for n in props),
                                    {"name": "unit", "label": "unit", "field": "unit", "align": "left"}]
            racket_table.rows = racket_rows(props)
            racket_table.update()
            racket_table.visible = bool(props)

        def show_run(run_id, curves):
            """The 3-D view of ``run_id``: its recorded frames from the peak force on, else its snapshot."""
            snapshot = history.snapshot(run_id)
            frames = history.frames(run_id)
            player_timer.active = False
            state.update(shown=run_id, frames=frames)
            if not frames:
                state["clouds"] = draw(view, snapshot)
                player.visible = False
                return
            k = 0
            if "normal_force" in curves and len(curves["normal_force"]):
                t_peak = curves["time"][int(curves["normal_force"].argmax())]
                k = int(abs(frames["time"] - t_peak).argmin())
            state["clouds"] = draw(view, frame_snapshot(frames, k, snapshot.get("half")))
            slider.props(f"max={len(frames['time']) - 1}")
            slider.value = k
            time_label.text = time_text(frames, k)
            player.visible = True

        def to_frame(k):
            frames = state["frames"]
            if not frames or k is None:
                return
            k = int(k)
            show_frame(state["clouds"], frames, k)
            time_label.text = time_text(frames, k)

        def toggle_play():
            player_timer.active = not player_timer.active
            play.text = "pause" if player_timer.active else "play"
            if player_timer.active and state["frames"] and slider.value >= len(state["frames"]["time"]) - 1:
                slider.value = 0

        def step():
            n = len(state["frames"].get("time", ()))
            if n == 0 or slider.value >= n - 1:
                player_timer.active = False
                play.text = "play"
                return
            slider.value = int(slider.value) + 1

        def tick():
            job = runner.jobs.get(state["current"]) if state["current"] else None
            waiting = runner.waiting()
            queue_label.text = (f"{len(runner.working())} running, {len(waiting)} queued "
                                f"({runner.slots} at once)")
            if job is None:
                return
            bar.value = job.fraction
            text = {"queued": "queued", "running": f"running: {job.stage or 'starting'} {100 * job.fraction:.0f} %",
                    "done": "done", "failed": f"failed: {job.error}", "cancelled": "cancelled"}[job.status]
            status.text = f"run {job.id[:6]} {text}"
            if job.status in ("done", "failed") and state.get("finished") != job.id:
                state["finished"] = job.id
                refresh_history()
                pick_a.value = job.id
                show()

        refresh_history()
        ui.timer(POLL_INTERVAL, tick)
        ui.timer(1.0, studies.tick)

    return history, runner


def serve(host: str = "127.0.0.1", port: int = 8080, out: str | Path = "tennis-runs", *, open_browser: bool = False,
          slots: int | None = None) -> None:
    """Run the server until it is stopped (Ctrl-C)."""
    create(out, slots=slots)
    ui.run(host=host, port=port, title="tennis-fe", reload=False, show=open_browser, show_welcome_message=False,
           favicon=None)
