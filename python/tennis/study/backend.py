"""What the study engine needs from the simulator, behind one small interface.

A `Backend` validates and hashes spec dicts in the study process, and names the run
function that the workers call. The real backend is the `tennis` package:

    spec = tennis.spec_from_dict(d); tennis.spec_to_dict(spec); tennis.spec_hash(spec)
    tennis.run(spec, threads=1).summary

The run function is picklable (a module-level function or a dataclass instance), takes
the spec dict of one run and returns its summary dict (JSON-able numbers); it may raise,
and the runner records the error. `backend_from_env` picks the cheap test double of
`tennis.study.fake` when TENNIS_STUDY_FAKE is set (used by tests only).
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from tennis.study.errors import StudyError

RunFn = Callable[[dict], dict]


@dataclass(frozen=True)
class Backend:
    """spec_check(d) -> (normalised spec dict, spec hash); raises ValueError naming the field.

    run_fn: the picklable function a worker calls with the (unnormalised) spec dict of a run.
    name: "tennis" or "fake", for reports.
    """

    spec_check: Callable[[dict], tuple[dict, str]]
    run_fn: RunFn
    name: str = "tennis"


def backend_real() -> Backend:
    """The `tennis` package itself; StudyError if it cannot be imported."""
    tennis = tennis_spec_module()
    if tennis is None:
        raise StudyError(
            "the tennis package is not importable with spec_from_dict: build the compiled core "
            "and install the package first"
        )

    return Backend(spec_check=spec_check_with(tennis), run_fn=run_real, name="tennis")


def spec_check_with(tennis) -> Callable[[dict], tuple[dict, str]]:
    """A spec_check built on tennis.spec_from_dict / spec_to_dict / spec_hash. The hash
    also covers the model revision (version, presets), so recalibrated presets give
    new run identities and a resumed study does not reuse results of the old model."""
    from tennis.revision import model_revision

    revision = model_revision()

    def spec_check(d: dict) -> tuple[dict, str]:
        spec = tennis.spec_from_dict(d)
        norm = json_clean(tennis.spec_to_dict(spec))
        return norm, str(tennis.spec_hash({"spec": norm, "model_revision": revision}))

    return spec_check


def backend_from_env(environ: dict | None = None) -> Backend:
    """The fake backend when TENNIS_STUDY_FAKE is set, else the real one."""
    environ = os.environ if environ is None else environ
    setting = environ.get("TENNIS_STUDY_FAKE", "")
    if not setting:
        return backend_real()
    from tennis.study import fake

    return fake.backend_fake(fake.fake_run_parse(setting, log_path=environ.get("TENNIS_STUDY_FAKE_LOG")))


def run_real(spec_dict: dict) -> dict:
    """Run one spec with the Rust core on one thread; returns the JSON-able summary."""
    os.environ.setdefault("RAYON_NUM_THREADS", "1")
    import tennis

    result = tennis.run(tennis.spec_from_dict(spec_dict), threads=1)
    return json_clean(result.summary)


def json_clean(value: Any) -> Any:
    """A plain-JSON copy (numpy scalars and arrays become floats and lists)."""
    return json.loads(json.dumps(value, default=_json_default))


def _json_default(x: Any) -> Any:
    if hasattr(x, "tolist"):
        return x.tolist()
    if hasattr(x, "item"):
        return x.item()
    raise TypeError(f"not JSON-able: {type(x).__name__}")


def tennis_spec_module():
    try:
        import tennis
    except ImportError:
        return None
    needed = ("spec_from_dict", "spec_to_dict", "spec_hash")
    try:
        if all(hasattr(tennis, name) for name in needed):
            return tennis
    except ImportError:  # a lazy attribute that needs the compiled core
        return None
    return None
