"""Rigid impact surfaces and their ball friction.

Source: reference thesis, ``[contact] ball_rigid_friction`` (smooth acrylic hard court).
"""

#: surface name -> Coulomb friction coefficient ball–surface [-]
SURFACES: dict[str, float] = {
    "hard": 0.62,
}
