"""Trends of the reference head-clamped experiments (issue "String-bed and
head-clamped racket", section 7), on the coarse ball and the clamped rigid frame.

Base shot: 30 m/s, 40 deg from the bed normal, 200 rad/s inbound backspin
(spin = -200, DESIGN.md "Frames and signs"), at the reference centre impact
(0.029, -0.017) m. Each test changes one thing from it; runs are shared.
"""

import math

import numpy as np
import pytest

import tennis
from tennis.itf import DROP_HEIGHT, GRAVITY
from tennis.results.rebound import contact_window

pytestmark = [pytest.mark.slow, pytest.mark.core]

BASE = {"kind": "racket", "mount": "head-clamped", "speed": 30.0, "angle": 40.0, "spin": -200.0,
        "at": [0.029, -0.017], "ball": {"mesh": "coarse"}}
_RUNS: dict = {}


def shot(**change):
    """Result of the base shot with ``change`` applied (memoised over the module)."""
    key = tuple(sorted(change.items()))
    if key not in _RUNS:
        _RUNS[key] = tennis.run(tennis.spec_from_dict({**BASE, **change}))
    return _RUNS[key]


def s(**change) -> dict:
    return shot(**change).summary


def test_rebound_speed_falls_with_inbound_angle():
    v = [s(angle=a)["rebound_speed"] for a in (20.0, 40.0, 60.0)]
    assert v[0] > v[1] > v[2], v


def test_rebound_speed_and_spin_fall_with_inbound_backspin():
    rows = [s(spin=-b) for b in (0.0, 200.0, 400.0)]
    v = [r["rebound_speed"] for r in rows]
    w = [r["rebound_spin"] for r in rows]
    assert v[0] > v[1] > v[2], v
    assert w[0] > w[1] > w[2], w
    assert w[0] > 0.0  # a ball arriving without spin leaves with topspin


def test_lower_tension_gives_higher_rebound_speed():
    assert s(tension=200.0)["rebound_speed"] > s()["rebound_speed"]


def test_tangential_force_reverses_sign_near_mid_contact():
    h = shot().history
    t, fn, ft = h["time"], h["normal_force"], h["tangential_force_along_travel"]
    t0, t1 = contact_window(t, fn)
    on = (t >= t0) & (t <= t1)
    ft_on, t_on = ft[on], t[on]
    # friction first brakes the ball's travel, then drives it (the spin reverses)
    assert ft_on[: len(ft_on) // 5].mean() < 0.0 < ft_on[-len(ft_on) // 3:].max()
    # the reversal: the first sample after the braking peak where the force turns positive
    peak = int(np.argmin(ft_on))
    turn = peak + int(np.argmax(ft_on[peak:] > 0.0))
    fraction = (t_on[turn] - t0) / (t1 - t0)
    assert 0.3 < fraction < 0.7, fraction


def test_lower_ball_string_friction_gives_more_spin():
    assert s(ball_string_friction=0.2)["rebound_spin"] > s()["rebound_spin"]


# "Slightly" is read as: within 3 % of the rebound speed, 2 deg of the rebound angle
# and 10 % of the spin, each a few times the coarse-vs-default ball-mesh difference
# at the base shot (about 1 %, under 1 deg, 1 %), so a dependence the mesh cannot
# explain fails it. The model does not meet it: with friction 0.01 the mains slide
# along the crosses with the ball and snap back while it leaves, which turns tangential
# speed into topspin (rebound angle 14.1 -> 4.5 deg, spin 225 -> 324 rad/s on the coarse
# ball); at 0.3 the angle moves by 3.3 deg. The reference model found little change;
# measurements of lubricated crossings found 14-58 % more spin (docs/stringbed.md).
# The string-string contact is conservative (smooth centre lines), so this is not
# energy the contact makes: with the earlier, non-conservative normal it was
# 14.9 -> 3.1 deg and 222 -> 334 rad/s.
# Strict: the test reports when the model comes to agree.
@pytest.mark.xfail(strict=True, reason="string snapback: the rebound angle and spin depend on string-string "
                                       "friction more than the reference found (docs/stringbed.md)")
@pytest.mark.parametrize("friction", [0.01, 0.3])
def test_string_string_friction_changes_the_rebound_only_slightly(friction):
    base, other = s(), s(string_friction=friction)
    assert abs(other["rebound_speed"] / base["rebound_speed"] - 1) < 0.03
    assert abs(other["rebound_angle_deg"] - base["rebound_angle_deg"]) < 2.0
    assert abs(other["rebound_spin"] / base["rebound_spin"] - 1) < 0.10


def test_string_string_friction_leaves_the_rebound_speed_and_gives_snapback_spin():
    """What the model does show: the rebound speed stays within 3 % of the base (0.1)
    for 0.01 and 0.3, and the most slippery strings give the most topspin and the
    lowest rebound angle."""
    rows = [s(string_friction=f) for f in (0.01, 0.3)] + [s()]
    v = [r["rebound_speed"] for r in rows]
    assert all(abs(u / v[-1] - 1) < 0.03 for u in v), v
    slippery = rows[0]
    assert slippery["rebound_spin"] > max(r["rebound_spin"] for r in rows[1:])
    assert slippery["rebound_angle_deg"] < min(r["rebound_angle_deg"] for r in rows[1:])


def test_lubricated_crossings_give_the_measured_spin_gain():
    """Lindsey (2011, validation/stringbed.py LUBRICATION): lubricating the crossings
    gave 14-58 % more spin at 22 m/s, 28 deg, 330 rad/s backspin. Read as halving the
    reference's string-string friction 0.1, the model's gain lay in that range with the
    least-distance contact gap (coarse ball: 91 -> 112 rad/s, +23 %); with the smooth gap
    it was 74 % (60 -> 105 rad/s) while the felt's hourglass force kept its crushed
    stiffness, and is 31 % (58 -> 76 rad/s) with the force following the felt's shape. No
    coefficients were measured, so the experiment bounds the model's sensitivity only
    under that reading."""
    from validation.stringbed import LUBRICATION as lub
    shot = {**BASE, "speed": lub["speed"], "angle": lub["angle"], "spin": -lub["backspin"], "tension": lub["tension"]}
    dry, wet = (tennis.run(tennis.spec_from_dict({**shot, "string_friction": f})).summary for f in (0.1, 0.05))
    gain = wet["rebound_spin"] / dry["rebound_spin"] - 1
    lo, hi = lub["measured_gain"]
    print(f"lubrication at 22 m/s, 28 deg, B 330: spin {dry['rebound_spin']:.0f} -> {wet['rebound_spin']:.0f} rad/s ({gain:+.0%})")
    assert lo < gain < hi, gain


def test_drop_on_the_head_clamped_bed():
    """The ITF drop (2.54 m) onto the clamped bed at the GSC: the strings return more of
    the energy than a rigid floor does (the ball deforms less)."""
    v = math.sqrt(2 * GRAVITY * DROP_HEIGHT)
    r = s(speed=v, angle=0.0, spin=0.0, at=(0.0, 0.0))
    print(f"2.54 m drop on the head-clamped bed: COR {r['normal_cor']:.3f}, contact {r['contact_time_ms']:.2f} ms")
    assert 0.7 < r["normal_cor"] < 1.0
    assert r["energy_error"] < 0.02


def teardown_module():
    # the measured figures, for the record (pytest -s)
    for key, r in _RUNS.items():
        m = r.summary
        print(dict(key), {k: round(m[k], 3) for k in ("rebound_speed", "rebound_angle_deg", "rebound_spin",
                                                     "normal_cor", "contact_time_ms", "energy_error", "steps")})
