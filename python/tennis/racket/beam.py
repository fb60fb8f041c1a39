"""3-D Euler-Bernoulli beam elements (6 dof per node) and thin-walled sections.

Node dof order: (u_x, u_y, u_z, theta_x, theta_y, theta_z) [m, rad]. Element local
axes: e1 along the beam, e3 the section depth direction (the bed normal), e2 = e3 x e1.
Stiffness and consistent mass follow Przemieniecki, *Theory of Matrix Structural
Analysis* (1968), ch. 5 and 11: cubic Hermite bending in both planes, linear axial
and torsion; the mass carries the section's polar mass moment on the torsion dof
(bending rotary inertia is left out, as Euler-Bernoulli does). The geometric
stiffness is the consistent one of an axial force N (tension > 0).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Section:
    """Beam section: area [m^2]; i_out: second moment for out-of-plane bending (about e2) [m^4];
    i_in: for in-plane bending (about e3) [m^4]; j: torsion constant [m^4]; i_polar: polar
    second moment i_out + i_in [m^4]."""

    area: float
    i_out: float
    i_in: float
    j: float

    @property
    def i_polar(self) -> float:
        return self.i_out + self.i_in


def hollow_rectangle(width: float, depth: float, wall: float) -> Section:
    """Hollow rectangle, outer width (along e2) x depth (along e3) [m], wall thickness [m];
    torsion constant from Bredt's thin-walled formula 4 A_m^2 t / s_m."""
    wi, di = width - 2 * wall, depth - 2 * wall
    area = width * depth - wi * di
    i_out = (width * depth**3 - wi * di**3) / 12
    i_in = (depth * width**3 - di * wi**3) / 12
    am = (width - wall) * (depth - wall)
    j = 4 * am**2 * wall / (2 * (width - wall + depth - wall))
    return Section(area=area, i_out=i_out, i_in=i_in, j=j)


def rotation(x1: np.ndarray, x2: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Rows e1, e2, e3 of the element's local axes, shape (3, 3)."""
    e1 = (x2 - x1) / np.linalg.norm(x2 - x1)
    e3 = normal - e1 * (normal @ e1)
    e3 /= np.linalg.norm(e3)
    return np.array([e1, np.cross(e3, e1), e3])


def _bending(c: float, ell: float, plane_z: bool) -> np.ndarray:
    """Hermite block on (v1, th1, v2, th2); plane_z flips the coupling signs for the x-z plane."""
    s = -1.0 if plane_z else 1.0
    return c * np.array([[12, s * 6 * ell, -12, s * 6 * ell],
                         [s * 6 * ell, 4 * ell**2, -s * 6 * ell, 2 * ell**2],
                         [-12, -s * 6 * ell, 12, -s * 6 * ell],
                         [s * 6 * ell, 2 * ell**2, -s * 6 * ell, 4 * ell**2]])


_XY = [1, 5, 7, 11]   # v, theta_z: in-plane bending (about e3)
_XZ = [2, 4, 8, 10]   # w, theta_y: out-of-plane bending (about e2)


def local_stiffness(ell, ea, ei_out, ei_in, gj) -> np.ndarray:
    """Local 12 x 12 stiffness [N/m, N, N m] of one element; EA [N], EI [N m^2], GJ [N m^2]."""
    k = np.zeros((12, 12))
    for (i, j), c in (((0, 6), ea / ell), ((3, 9), gj / ell)):
        k[np.ix_([i, j], [i, j])] += c * np.array([[1, -1], [-1, 1]])
    k[np.ix_(_XY, _XY)] += _bending(ei_in / ell**3, ell, False)
    k[np.ix_(_XZ, _XZ)] += _bending(ei_out / ell**3, ell, True)
    return k


def local_mass(ell, mu, mu_polar) -> np.ndarray:
    """Local 12 x 12 consistent mass [kg, kg m, kg m^2]; mu [kg/m], mu_polar: polar mass moment per length [kg m]."""
    m = np.zeros((12, 12))
    for (i, j), c in (((0, 6), mu * ell / 6), ((3, 9), mu_polar * ell / 6)):
        m[np.ix_([i, j], [i, j])] += c * np.array([[2, 1], [1, 2]])
    for idx, s in ((_XY, 1.0), (_XZ, -1.0)):
        m[np.ix_(idx, idx)] += mu * ell / 420 * np.array(
            [[156, s * 22 * ell, 54, -s * 13 * ell],
             [s * 22 * ell, 4 * ell**2, s * 13 * ell, -3 * ell**2],
             [54, s * 13 * ell, 156, -s * 22 * ell],
             [-s * 13 * ell, -3 * ell**2, -s * 22 * ell, 4 * ell**2]])
    return m


def local_geometric(ell, axial_force) -> np.ndarray:
    """Local 12 x 12 geometric stiffness [N/m] of an axial force [N] (tension > 0)."""
    g = np.zeros((12, 12))
    for idx, s in ((_XY, 1.0), (_XZ, -1.0)):
        g[np.ix_(idx, idx)] += axial_force / (30 * ell) * np.array(
            [[36, s * 3 * ell, -36, s * 3 * ell],
             [s * 3 * ell, 4 * ell**2, -s * 3 * ell, -ell**2],
             [-36, -s * 3 * ell, 36, -s * 3 * ell],
             [s * 3 * ell, -ell**2, -s * 3 * ell, 4 * ell**2]])
    return g


def to_global(local: np.ndarray, r: np.ndarray) -> np.ndarray:
    """T^T A T with T = blockdiag(r, r, r, r)."""
    t = np.kron(np.eye(4), r)
    return t.T @ local @ t


def element_dofs(i: int, j: int) -> np.ndarray:
    return np.r_[6 * i:6 * i + 6, 6 * j:6 * j + 6]


def rigid_link(offset: np.ndarray) -> np.ndarray:
    """G, shape (3, 6): translation of a point at ``offset`` [m] from a node, rigidly attached:
    u_point = u_node + theta_node x offset."""
    rx, ry, rz = offset
    return np.hstack([np.eye(3), -np.array([[0.0, -rz, ry], [rz, 0.0, -rx], [-ry, rx, 0.0]])])


def rigid_modes(node_x: np.ndarray) -> np.ndarray:
    """The six rigid-body vectors (translations x, y, z; rotations about x, y, z through the origin),
    shape (6 node_count, 6) [m per unit translation / rad]."""
    n = len(node_x)
    r = np.zeros((6 * n, 6))
    for k in range(3):
        r[k::6, k] = 1.0
        r[3 + k::6, 3 + k] = 1.0
        axis = np.eye(3)[k]
        r[np.arange(6 * n).reshape(n, 6)[:, :3], 3 + k] = np.cross(axis, node_x)
    return r
