"""Presets: balls and surfaces, with the source of every figure."""

from tennis.presets.ball import BALL_PRESETS, PRINCE_TOUR
from tennis.presets.surfaces import SURFACES

__all__ = ["BALL_PRESETS", "PRINCE_TOUR", "SURFACES"]
