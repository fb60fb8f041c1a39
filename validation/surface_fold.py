"""Does the ball's outer surface (the felt) fold through itself? The check behind the
felt's self-contact (docs/notes/2026-12-25-felt-self-contact.md): on the recorded states
of a run, every side of the outer surface's quads against every triangle (each quad split
into four about its centroid) of a quad that shares no node with it (a crossing: the
surface passed through itself; the centroid-to-corner edges are not tested), each quad's four triangles against its
mean normal (one facing against it: the face folded back over itself), and each outer node's closest
approach to a triangle of a quad it is not a corner of (how near a fold came to
touching). Both are exact tests on the pairs whose boxes overlap.

Usage::

    python -m validation.surface_fold forehand head_clamped_centre   # golden shot names
    python -m validation.surface_fold --spec '{"kind": "racket", "mount": "stringbed", "speed": 29.7,
        "angle": 57.4, "spin": -600, "at": [0.07, 0.0]}'                # any shot
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

#: the closest approach looked for [m]: pairs farther apart than this are not measured
REACH = 2e-3
#: faces of a hexahedron in its node order (tennis.mesh's ordering)
HEX_FACES = ((0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7))


def outer_quads(cells: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The quads (q, 4) of the ball's outer surface: faces of one hexahedron only, farther from
    the centre than the core's inner surface (cells (e, 8), x [m] (n, 3) at rest)."""
    faces = np.asarray(cells)[:, np.array(HEX_FACES)].reshape(-1, 4)
    key = np.sort(faces, axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    boundary = faces[counts[inverse.ravel()] == 1]
    r = np.linalg.norm(x[boundary].mean(axis=1) - x.mean(axis=0), axis=1)
    return boundary[r > 0.5 * (r.min() + r.max())]


def _triangles(x: np.ndarray, quads: np.ndarray):
    """Corners a, b, c [m] (4q, 3) of the quads' four triangles about their centroids, and the
    quad of each (4q,)."""
    centre = x[quads].mean(axis=1)
    a = np.concatenate([x[quads[:, k]] for k in range(4)])
    b = np.concatenate([x[quads[:, (k + 1) % 4]] for k in range(4)])
    return a, b, np.concatenate([centre] * 4), np.tile(np.arange(len(quads)), 4)


def _overlap(lo1, hi1, lo2, hi2, margin: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Index pairs (i, j) whose boxes [lo, hi] (n, 3) overlap within ``margin`` [m]."""
    ok = np.all((lo1[:, None, :] <= hi2[None, :, :] + margin) & (lo2[None, :, :] <= hi1[:, None, :] + margin), axis=2)
    return np.nonzero(ok)


def crossings(x: np.ndarray, quads: np.ndarray) -> int:
    """Sides of the surface ``quads`` that pass through a triangle of a quad sharing no node
    with them, each counted once, at positions ``x`` [m] (Moller-Trumbore on the pairs whose
    boxes overlap)."""
    edges = np.unique(np.sort(np.concatenate([quads[:, [k, (k + 1) % 4]] for k in range(4)]), axis=1), axis=0)
    a, b, c, tq = _triangles(x, quads)
    p, q = x[edges[:, 0]], x[edges[:, 1]]
    tlo, thi = np.minimum(np.minimum(a, b), c), np.maximum(np.maximum(a, b), c)
    i, j = _overlap(np.minimum(p, q), np.maximum(p, q), tlo, thi)
    shared = np.any(quads[tq[j]][:, :, None] == edges[i][:, None, :], axis=(1, 2))
    i, j = i[~shared], j[~shared]
    d, e1, e2 = q[i] - p[i], b[j] - a[j], c[j] - a[j]
    h = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, h)
    ok = np.abs(det) > 1e-30
    f = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = p[i] - a[j]
    u = f * np.einsum("ij,ij->i", s, h)
    r = np.cross(s, e1)
    v = f * np.einsum("ij,ij->i", d, r)
    t = f * np.einsum("ij,ij->i", e2, r)
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0) & (t < 1)
    return int(len(np.unique(i[hit])))


def turned_over(x: np.ndarray, quads: np.ndarray) -> int:
    """Quads of which a triangle (about the centroid) faces against the quad's mean normal, at
    positions ``x`` [m]: the face folded back over itself, which ``crossings`` (pairs of quads
    that share no node) cannot see."""
    centre = x[quads].mean(axis=1)
    normals = np.stack([np.cross(x[quads[:, k]] - centre, x[quads[:, (k + 1) % 4]] - centre) for k in range(4)], axis=1)
    return int(np.count_nonzero((np.einsum("qkj,qj->qk", normals, normals.sum(axis=1)) < 0).any(axis=1)))


def _point_triangle(p, a, b, c) -> np.ndarray:
    """Distances [m] (n,) from points p to triangles (a, b, c), row by row (Ericson's regions)."""
    ab, ac, ap = b - a, c - a, p - a
    dot = lambda u, w: np.einsum("ij,ij->i", u, w)  # noqa: E731
    d1, d2 = dot(ab, ap), dot(ac, ap)
    bp, cp = p - b, p - c
    d3, d4, d5, d6 = dot(ab, bp), dot(ac, bp), dot(ab, cp), dot(ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = va + vb + vc
        v, w = vb / denom, vc / denom
        closest = a + ab * v[:, None] + ac * w[:, None]
        # on an edge or a corner: the nearest of the three edges
        seg = lambda s, e: s + (e - s) * np.clip(dot(p - s, e - s) / dot(e - s, e - s), 0, 1)[:, None]  # noqa: E731
        edge = np.stack([seg(a, b), seg(b, c), seg(c, a)])
        inside = (va >= 0) & (vb >= 0) & (vc >= 0) & (denom > 0)
    dist_edge = np.linalg.norm(edge - p[None], axis=2).min(axis=0)
    return np.where(inside, np.linalg.norm(closest - p, axis=1), dist_edge)


def closest_approach(x: np.ndarray, quads: np.ndarray, reach: float = REACH) -> float:
    """The least distance [m] from an outer node to a triangle of a quad it is not a corner of,
    at positions ``x`` [m]; ``reach`` when none comes nearer than that."""
    nodes = np.unique(quads)
    a, b, c, tq = _triangles(x, quads)
    tlo, thi = np.minimum(np.minimum(a, b), c), np.maximum(np.maximum(a, b), c)
    i, j = _overlap(x[nodes], x[nodes], tlo, thi, margin=reach)
    corner = np.any(quads[tq[j]] == nodes[i][:, None], axis=1)
    i, j = i[~corner], j[~corner]
    if len(i) == 0:
        return reach
    return float(min(reach, _point_triangle(x[nodes[i]], a[j], b[j], c[j]).min()))


def surface_fold(states) -> dict:
    """Over the recorded frames of ``states`` (tennis.results.states.States): the frames whose
    outer surface crosses itself, the first and last of them [ms] (NaN: none), the most crossing
    edges in one frame, the frames with a quad folded back over itself (``turned_over``) and the
    most such quads in one, and the closest approach [mm] with its time [ms] (``REACH`` when
    nothing came nearer)."""
    quads = outer_quads(states.ball_cells, states.ball_x[0])
    crossed, most, best, when, times, over, most_over = 0, 0, REACH, float("nan"), [], 0, 0
    for f in range(len(states)):
        n, folded = crossings(states.ball_x[f], quads), turned_over(states.ball_x[f], quads)
        over, most_over = over + (folded > 0), max(most_over, folded)
        crossed, most = crossed + (n > 0), max(most, n)
        if n:
            times.append(float(states.time[f]))
        d = closest_approach(states.ball_x[f], quads)
        if d < best:
            best, when = d, float(states.time[f])
    first, last = (min(times) * 1e3, max(times) * 1e3) if times else (float("nan"), float("nan"))
    return {"frames": len(states), "frames_crossed": crossed, "first_crossed_ms": first, "last_crossed_ms": last,
            "most_crossing_edges": most, "frames_turned_over": over, "most_quads_turned_over": most_over,
            "closest_approach_mm": best * 1e3, "closest_at_ms": when * 1e3,
            "at_rest_mm": closest_approach(states.ball_x[0], quads, reach=0.02) * 1e3}


def main(argv=None) -> int:
    import tennis
    from validation.goldens import MESH, SHOTS

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("shots", nargs="*", help=f"golden shots, on their mesh: {', '.join(SHOTS)}")
    ap.add_argument("--spec", action="append", default=[], help="a shot spec as JSON (repeatable)")
    ap.add_argument("--interval", type=float, default=2e-5, help="record interval [s]")
    args = ap.parse_args(argv)
    unknown = [s for s in args.shots if s not in SHOTS]
    if unknown:
        ap.error(f"shots = {unknown}: allowed {', '.join(SHOTS)}")
    runs = [(name, {**SHOTS[name][1], "mesh": MESH}) for name in args.shots] + [(s, json.loads(s)) for s in args.spec]
    for name, spec in runs:
        r = tennis.run(spec, record_interval=args.interval)
        print(name, json.dumps({k: round(v, 4) for k, v in surface_fold(r.states).items()}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
