"""Validation series that run as studies: one resumable study folder (catalog, atomic
writes) per series, on parallel workers."""

from __future__ import annotations

from pathlib import Path


def run_study(study: dict, folder: str | Path, workers: int | None = 2, progress: bool = False):
    """Run (or resume) the study-file dict ``study`` into ``folder``; returns (the engine's
    StudyReport, the done run records in run order). ``workers`` 1 or None: serial."""
    from tennis.study.catalog import Catalog
    from tennis.study.engine import study_run
    from tennis.study.folder import StudyFolder
    from tennis.study.runner import DaskRunner, SerialRunner
    from tennis.study.spec import study_from_dict

    runner = SerialRunner() if workers in (None, 1) else DaskRunner(workers=workers)
    report = study_run(study_from_dict(study), folder, runner=runner, progress=progress)
    with Catalog(StudyFolder(folder).catalog_path) as catalog:
        records = catalog.runs(statuses=["done"])
    return report, records
