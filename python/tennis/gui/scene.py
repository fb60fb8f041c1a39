"""The 3-D view and the curves of a run.

The view draws one state of the run: the ball's nodes, the strings' nodes and the bed's
oval outline (the frame's inner edge), in the racket frame scaled to decimetres (three.js'
default camera frames a few units). The state is a recorded frame (tennis.gui.recorded,
picked by the Results tab's time slider: ``show_frame`` moves the points) or, for a run
without recorded states, the largest-deformation state (Result.snapshot_x).
"""

from __future__ import annotations

import numpy as np
from nicegui import ui

from tennis.results.keys import LABELS

#: metres -> scene units
SCALE = 10.0
#: the summary rows of the results table, in order (their labels, with the unit: tennis.results.keys.label)
SUMMARY_ROWS = tuple(LABELS)


#: the colours of the ball's and the strings' points
COLOURS = {"ball": [0.85, 0.9, 0.1], "strings": [0.2, 0.2, 0.25]}


def draw(scene: ui.scene, snapshot: dict) -> dict:
    """Replace ``scene``'s objects by the ball, strings and outline of ``snapshot`` (ball, strings:
    positions [m]; half: the bed's half-axes [m]); returns the point clouds by name."""
    scene.clear()
    clouds = {}
    if not snapshot:
        return clouds
    with scene:
        ball = SCALE * np.asarray(snapshot["ball"])
        clouds["ball"] = scene.point_cloud(ball.tolist(), colors=[COLOURS["ball"]] * len(ball), point_size=0.08)
        if "strings" in snapshot:
            strings = SCALE * np.asarray(snapshot["strings"])
            clouds["strings"] = scene.point_cloud(strings.tolist(), colors=[COLOURS["strings"]] * len(strings),
                                                  point_size=0.04)
            a, b = (SCALE * v for v in snapshot["half"])
            t = np.linspace(0.0, 2 * np.pi, 97)
            outline = np.column_stack([b * np.cos(t), a * np.sin(t), np.zeros_like(t)])
            for p, q in zip(outline[:-1], outline[1:]):
                scene.line(p.tolist(), q.tolist()).material("#3050c0")
    scene.move_camera(x=0.0, y=-2.4, z=1.8, look_at_x=0.0, look_at_y=0.0, look_at_z=0.0, duration=0.0)
    return clouds


def frame_snapshot(frames: dict, k: int, half) -> dict:
    """The state ``draw`` takes of the recorded frame ``k`` of ``frames`` (tennis.gui.recorded.view_frames)."""
    out = {"ball": frames["ball"][k]}
    if len(frames["strings"][k]) and half is not None:
        out.update(strings=frames["strings"][k], half=half)
    return out


def show_frame(clouds: dict, frames: dict, k: int) -> None:
    """Move the point clouds of ``draw`` to the recorded frame ``k``."""
    for name, cloud in clouds.items():
        x = SCALE * np.asarray(frames[name][k])
        cloud.set_points(x.tolist(), [COLOURS[name]] * len(x))


def time_text(frames: dict, k: int) -> str:
    """The time label of the recorded frame ``k``."""
    return f"t = {1e3 * float(frames['time'][k]):.3f} ms (frame {k + 1} of {len(frames['time'])})"


def force_chart_options(curves: dict[str, dict], key: str = "normal_force", scale: float = 1.0,
                        name: str = "normal force [N]") -> dict:
    """ECharts options of ``key`` (times ``scale``, axis ``name``) against time [ms] for each run
    (label -> curves), overlaid."""
    series = []
    for label, c in curves.items():
        if key not in c or "time" not in c:
            continue
        t, y = 1e3 * np.asarray(c["time"]), scale * np.asarray(c[key])
        series.append({"name": label, "type": "line", "showSymbol": False,
                       "data": [[float(a), float(b)] for a, b in zip(t, y)]})
    return {"animation": False, "legend": {"top": 0}, "tooltip": {"trigger": "axis"},
            "xAxis": {"type": "value", "name": "time [ms]"}, "yAxis": {"type": "value", "name": name},
            "series": series}


#: pixels per millimetre of the string-bed drawing of the Shot tab
BED_PX_PER_MM = 1.2


def bed_size(half_length: float, half_width: float) -> tuple[int, int]:
    """(width, height) [px] of the drawing of a bed of half-axes [m]."""
    return round(2e3 * half_width * BED_PX_PER_MM), round(2e3 * half_length * BED_PX_PER_MM)


def bed_point(half_length: float, half_width: float, px: float, py: float) -> tuple[float, float]:
    """The impact point (x, y) [m], racket frame, of a click at pixel (px, py) of the drawing."""
    w, h = bed_size(half_length, half_width)  # the drawing's centre: bed_svg's
    return round((px - w / 2) / BED_PX_PER_MM / 1e3, 4), round((h / 2 - py) / BED_PX_PER_MM / 1e3, 4)


def bed_svg(half_length: float, half_width: float, at: tuple[float, float], ball_radius: float,
            mains: int, crosses: int) -> str:
    """SVG of the bed's outline, its strings and the ball's footprint about ``at`` [m]."""
    w, h = bed_size(half_length, half_width)
    s = BED_PX_PER_MM * 1e3
    cx, cy = w / 2, h / 2
    parts = [f'<ellipse cx="{cx}" cy="{cy}" rx="{cx}" ry="{cy}" fill="#f4f4ef" stroke="#3050c0" stroke-width="3"/>']
    for i in range(mains):
        x = (i + 1) * w / (mains + 1)
        half = cy * np.sqrt(max(0.0, 1 - ((x - cx) / cx) ** 2))
        parts.append(f'<line x1="{x:.1f}" y1="{cy - half:.1f}" x2="{x:.1f}" y2="{cy + half:.1f}" stroke="#999"/>')
    for j in range(crosses):
        y = (j + 1) * h / (crosses + 1)
        half = cx * np.sqrt(max(0.0, 1 - ((y - cy) / cy) ** 2))
        parts.append(f'<line x1="{cx - half:.1f}" y1="{y:.1f}" x2="{cx + half:.1f}" y2="{y:.1f}" stroke="#999"/>')
    if at is not None and all(isinstance(v, (int, float)) for v in at):
        px, py = cx + s * at[0], cy - s * at[1]
        parts.append(f'<circle cx="{px:.1f}" cy="{py:.1f}" r="{s * ball_radius:.1f}" fill="#d8e619" '
                     'fill-opacity="0.6" stroke="#6a7000"/>')
        parts.append(f'<circle cx="{px:.1f}" cy="{py:.1f}" r="3" fill="#6a7000"/>')
    return "".join(parts)


def blank_source(w: int, h: int) -> str:
    """An empty SVG image of w x h px (the ground of an interactive image's drawing; no request)."""
    return f"data:image/svg+xml;utf8,<svg xmlns='http://www.w3.org/2000/svg' width='{w}' height='{h}'/>"
