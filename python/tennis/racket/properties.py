"""Racket mass properties from the assembled mass matrix.

The rigid-body vectors R (translations, rotations about the origin) give the exact
rigid inertia of the consistent beam mass plus the linked extra masses:
R^T M R = [[m I, m [c]x^T], [m [c]x, J_O]]. From it, in the racket frame (origin at
the GSC, y along the long axis): mass [kg]; balance: COM distance from the butt [m];
swingweight: moment of inertia about an axis parallel to x through the butt, or
10 cm from it [kg m^2]; twistweight: about the long axis (the y axis) [kg m^2];
recoil weight: about the axis parallel to x through the COM [kg m^2] (Brody, Cross &
Lindsey, *The Physics and Technology of Tennis*, 2002, ch. 2). Reports in kg cm^2
multiply by 1e4.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from tennis.racket import beam
from tennis.racket.model import FrameModel, build_model
from tennis.spec.racket import RacketSpec

SWINGWEIGHT_AXIS = 0.10  # m from the butt, the usual swingweight axis


@dataclass(frozen=True)
class RigidBody:
    """mass [kg]; com: centre of mass [m], shape (3,), racket frame; inertia: about the COM [kg m^2],
    shape (3, 3), racket-frame axes."""

    mass: float
    com: np.ndarray
    inertia: np.ndarray


def rigid_body(model: FrameModel) -> RigidBody:
    r = beam.rigid_modes(model.mesh.node_x)
    g = r.T @ model.mass @ r
    mass = g[0, 0]
    b = g[:3, 3:]
    com = np.array([b[1, 2], b[2, 0], b[0, 1]]) / mass
    j_origin = g[3:, 3:]
    j_com = j_origin - mass * (com @ com * np.eye(3) - np.outer(com, com))
    return RigidBody(mass=float(mass), com=com, inertia=0.5 * (j_com + j_com.T))


@dataclass(frozen=True)
class RacketProperties:
    """mass [kg]; balance [m from the butt]; balance_percent [% of length]; swingweight_butt,
    swingweight_10cm, twistweight, recoil_weight [kg m^2]; com [m] shape (3,)."""

    mass: float
    balance: float
    balance_percent: float
    swingweight_butt: float
    swingweight_10cm: float
    twistweight: float
    recoil_weight: float
    com: np.ndarray

    def report(self) -> dict:
        """JSON-able, with the customary units: g, cm, kg cm^2 (key names carry the unit)."""
        d = asdict(self)
        return {"mass_g": 1e3 * d["mass"], "balance_cm": 1e2 * d["balance"], "balance_percent": d["balance_percent"],
                "swingweight_butt_kgcm2": 1e4 * d["swingweight_butt"],
                "swingweight_10cm_kgcm2": 1e4 * d["swingweight_10cm"],
                "twistweight_kgcm2": 1e4 * d["twistweight"], "recoil_weight_kgcm2": 1e4 * d["recoil_weight"],
                "com_m": [float(c) for c in self.com]}


def properties_of(model: FrameModel) -> RacketProperties:
    rb = rigid_body(model)
    spec = model.spec
    butt = spec.butt_y
    dy = rb.com[1] - butt

    def about_x(y_axis: float) -> float:
        return float(rb.inertia[0, 0] + rb.mass * ((rb.com[1] - y_axis) ** 2 + rb.com[2] ** 2))

    twist = float(rb.inertia[1, 1] + rb.mass * (rb.com[0] ** 2 + rb.com[2] ** 2))
    return RacketProperties(mass=rb.mass, balance=float(dy), balance_percent=float(100 * dy / spec.length),
                            swingweight_butt=about_x(butt), swingweight_10cm=about_x(butt + SWINGWEIGHT_AXIS),
                            twistweight=twist, recoil_weight=float(rb.inertia[0, 0]), com=rb.com)


def racket_properties(spec: RacketSpec, *, strung: bool = False) -> RacketProperties:
    """Mass properties of the frame and its extra masses (strung: plus the string bed)."""
    return properties_of(build_model(spec, strung=strung, tension=False))
