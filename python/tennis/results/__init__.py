"""Results of a run: summary numbers, histories and plots."""

from tennis.results.result import Result

__all__ = ["Result"]
