"""The felt's self-contact (crates/fe-core/src/contact/ball_string/felt.rs): it never acts
where the felt does not meet itself (the golden shots on the default ball report 0, and
their figures did not move when it came: tests/validation/test_goldens.py), and it acts where a finer ball's felt folds over
the strings until it meets itself (docs/notes/2026-12-25-felt-self-contact.md)."""

import pytest

import tennis
from validation import goldens

pytestmark = [pytest.mark.slow]

HEAD_CLAMPED_CENTRE = goldens.SHOTS["head_clamped_centre"][1]


def test_the_fine_ball_felt_meets_itself_and_is_pushed_back():
    """137 node-steps on the fine ball (the same run bit for bit on any thread count), whose
    rebound then is 14.9462 m/s at 15.954 deg with 145.719 rad/s (without the self-contact it
    was 14.8492 m/s, 16.024 deg, 140.230 rad/s)."""
    s = tennis.run({**HEAD_CLAMPED_CENTRE, "ball": {"mesh": "fine"}}).summary
    assert s["felt_self_contacts"] == 137
    assert s["rebound_speed"] == pytest.approx(14.9462, abs=1e-4)
    assert s["rebound_angle_deg"] == pytest.approx(15.9541, abs=1e-3)
    assert s["rebound_spin"] == pytest.approx(145.7185, abs=1e-3)
