"""PNG of mode shapes: a top view and the displacement along the frame path per mode (u_z for
out-of-plane modes, u_x for in-plane ones), nodal points marked.
matplotlib is imported lazily (the ``plot`` extra)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tennis.racket.modal import ModeSet


def plot_modes(modes: ModeSet, path, *, spec=None, count: int = 4) -> Path:
    """Write a PNG of the first ``count`` modes of ``modes`` to ``path``; returns the path."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise ImportError("plotting needs matplotlib: pip install 'tennis-fe[plot]'") from None
    mesh = modes.mesh
    n = min(count, len(modes.mode_frequency))
    fig, axes = plt.subplots(2, n, figsize=(3.2 * n, 6.4), squeeze=False)
    butt = mesh.node_x[mesh.butt_node, 1]
    path_y = mesh.node_x[mesh.path_nodes, 1] - butt
    for i in range(n):
        t = modes.mode_shape[:, i].reshape(-1, 6)[:, :3]
        c = 2 if modes.mode_kind[i] in ("bending", "torsion") else 0   # in-plane modes: show u_x
        scale = np.abs(t[:, c]).max() or 1.0
        top = axes[0, i]
        sc = top.scatter(mesh.node_x[:, 0], mesh.node_x[:, 1] - butt, c=t[:, c] / scale, cmap="coolwarm",
                         vmin=-1, vmax=1, s=6)
        top.set_aspect("equal")
        top.set_title(f"{modes.mode_frequency[i]:.1f} Hz\n{modes.mode_kind[i]}", fontsize=9)
        top.set_xlabel("x [m]")
        if i == 0:
            top.set_ylabel("distance from butt [m]")
        side = axes[1, i]
        side.plot(path_y, t[mesh.path_nodes, c] / scale, "k-")
        for y in modes.mode_nodes[i]:
            side.axvline(y, color="tab:red", lw=0.8)
        side.axhline(0, color="0.6", lw=0.5)
        side.set_xlabel("distance from butt [m]")
        if i == 0:
            side.set_ylabel("shape: u_z (out of plane) or u_x (in plane) [-]")
    fig.colorbar(sc, ax=axes[0, :].tolist(), shrink=0.6, label="u_z or u_x, normalised [-]")
    name = spec.name if spec is not None else ""
    fig.suptitle(f"{name} {modes.mount} modes".strip())
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
