"""Errors the package raises: bad input (SpecError) and a diverging run (SimulationError)."""

from tennis._core import SimulationError  # noqa: F401  (re-exported)


class SpecError(ValueError):
    """A spec field outside its allowed values: the message names the field, the
    value, the allowed range and the unit."""


def check_range(field: str, value, lo: float, hi: float, unit: str, *, lo_open=False, hi_open=False) -> float:
    """Return ``value`` as float, or raise SpecError naming field, value, range and unit."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise SpecError(f"{field} = {value!r}: must be a number in {_interval(lo, hi, lo_open, hi_open)} {unit}") from None
    below = v <= lo if lo_open else v < lo
    above = v >= hi if hi_open else v > hi
    if v != v or below or above:
        raise SpecError(f"{field} = {value!r}: allowed {_interval(lo, hi, lo_open, hi_open)} {unit}")
    return v


def check_choice(field: str, value, choices) -> str:
    if value not in choices:
        raise SpecError(f"{field} = {value!r}: allowed one of {', '.join(sorted(choices))}")
    return value


def _interval(lo, hi, lo_open, hi_open) -> str:
    return f"{'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"
