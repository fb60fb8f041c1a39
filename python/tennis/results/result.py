"""Result of one run: ``summary`` (JSON-able numbers), ``history`` (arrays) and
``plot(path)``."""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np


@dataclass
class Result:
    """summary: dict of numbers (units in the key names or tennis docs);
    history: dict of arrays, one entry per output time: time [s], normal_force [N],
    tangential_force [N] (t, 3), com_x [m] (t, 3), com_v [m/s] (t, 3), omega [rad/s]
    (t, 3), extent_normal [m], gas_pressure [Pa], gas_volume [m^3], dt [s] and
    energy: dict of [J] arrays (kinetic, internal, strain, viscous,
    material_dissipation, hourglass, gas, contact, friction, external, total);
    snapshot_x: node positions [m] (n, 3) at the largest deformation;
    spec: the normalised spec dict. A racket shot's history adds bed_deflection [m],
    string_tension_change [N], frame_force [N] (t, 3) and tangential_force_along_travel
    [N]; extra holds its settled string-bed and final positions."""

    summary: dict
    history: dict
    spec: dict
    snapshot_x: np.ndarray | None = None
    mesh: object = field(default=None, repr=False)
    extra: dict = field(default_factory=dict, repr=False)

    def to_json(self) -> str:
        return json.dumps(self.summary, indent=2)

    def plot(self, path) -> None:
        """PNG: force–time, deformation–time and a cross-section at maximum deformation
        (a racket shot: forces, bed deflection and tension, and the ball on the bed)."""
        if self.spec.get("kind") == "racket":
            from tennis.results.plot_racket import plot_racket_impact

            plot_racket_impact(self, path)
            return
        from tennis.results.plot import plot_ball_impact

        plot_ball_impact(self, path)
