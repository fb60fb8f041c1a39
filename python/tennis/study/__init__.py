"""Parametric studies: many specs from one base spec and parameter axes.

    study file (TOML) -> spec.study_load -> engine.study_run -> catalog (SQLite, WAL) +
    one folder per run -> table (CSV), plot (trend plots), calibrate.fit (least squares)

Modules: spec (study files, axis expansion), backend (the simulator interface),
runner (serial and Dask runners), catalog, folder (layout, atomic writes), progress,
engine (plan, resume, record), table, plot, calibrate, cli (`tennis study ...`),
fake (a cheap stand-in simulator for tests). See docs/study.md.

Nothing heavy is imported here: dask, scipy and matplotlib are optional extras
('study', 'fit', 'plot'), loaded only by the functions that need them.
"""

from importlib import import_module

_EXPORTS = {
    "StudyError": "tennis.study.errors",
    "study_load": "tennis.study.spec",
    "study_from_toml": "tennis.study.spec",
    "study_points": "tennis.study.spec",
    "study_plan": "tennis.study.engine",
    "study_run": "tennis.study.engine",
    "DaskRunner": "tennis.study.runner",
    "SerialRunner": "tennis.study.runner",
    "Catalog": "tennis.study.catalog",
    "fit": "tennis.study.calibrate",
}

__all__ = list(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'tennis.study' has no attribute {name!r}")
