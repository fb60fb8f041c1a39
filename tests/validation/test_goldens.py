"""The golden shots (validation/goldens.py): each canonical shot's summary is the one
committed in validation/goldens.json, within 1e-6 relative (1e-9 absolute for round-off
around zero); counts and texts exactly. Regenerate with `make goldens`, which prints
old -> new per key."""

import functools
import json
import math

import pytest

from validation import docs, goldens

STORED = goldens.load()["shots"]


@functools.lru_cache(maxsize=None)
def _run(name: str, threads: int = 2) -> dict:
    """The flattened summary of a shot, run once per pytest run (read-only)."""
    new = goldens.run_shot(name, threads=threads)
    new.pop("__seconds__")
    return new


def test_every_shot_has_a_golden_of_its_own_spec():
    assert list(STORED) == list(goldens.SHOTS), "run `make goldens`"
    for name, entry in STORED.items():
        assert entry["spec"] == goldens.spec_of(name), f"{name}: the shot changed since its golden; run `make goldens`"


def test_the_docs_snapshot_holds_the_golden_figures():
    """The docs' tables are rendered from validation/results/ (validation.docs); where the
    validation run holds a golden shot, its figures are the golden's, so those tables are
    asserted against the code through the goldens. After `make goldens` moved them, refresh
    the snapshot: `make validate`, then `python -m validation.docs --snapshot validation/out`."""
    results = docs.load()
    linked = {name: goldens.snapshot_row(name, results) for name in goldens.SHOTS}
    assert [n for n, row in linked.items() if row is not None] == [
        "plate_5", "plate_30", "head_clamped_centre", "head_clamped_off_centre", "free_racket"]
    for name, row in linked.items():
        golden = STORED[name]["summary"]
        # flatten drops the timing keys (wall_time_s)
        for key, value in goldens.flatten(row or {}).items():
            have = golden[key if key in golden else key.replace("estimate_", "estimate.", 1)]
            assert goldens.close(have, value), (
                f"{name}: {key} is {value!r} in validation/results/, {have!r} in the golden")


@pytest.mark.core
@pytest.mark.parametrize("name", list(goldens.SHOTS))
def test_shot_matches_its_golden(name):
    changed = goldens.differences(STORED[name]["summary"], _run(name))
    assert not changed, f"{name}: " + "; ".join(f"{k}: {a!r} -> {b!r}" for k, a, b in changed[:10]) + (
        " (if intended: `make goldens`)")


@pytest.mark.core
def test_one_thread_gives_the_golden_of_two():
    """The goldens are made on 2 threads; the free racket (frame, strings, ball) on one
    thread gives the same figures, bit for bit."""
    assert _run("free_racket", threads=1) == _run("free_racket", threads=2)


@pytest.mark.core
def test_a_shot_one_part_in_1e5_faster_fails_its_golden(monkeypatch):
    about, spec = goldens.SHOTS["plate_30"]
    monkeypatch.setitem(goldens.SHOTS, "plate_30", (about, {**spec, "speed": spec["speed"] * (1 + 1e-5)}))
    new = goldens.run_shot("plate_30")
    moved = {k for k, _, _ in goldens.differences(STORED["plate_30"]["summary"], new)}
    assert {"rebound_speed", "inbound.speed", "peak_force_n", "max_deformation_mm"} <= moved, moved


def test_the_tolerance():
    assert goldens.close(16.0, 16.0 * (1 + 0.9e-6)) and not goldens.close(16.0, 16.0 * (1 + 1.1e-6))
    assert goldens.close(3e-17, -5e-10) and not goldens.close(0.0, 2e-9)
    assert goldens.close(1720, 1720) and not goldens.close(1720, 1721)
    assert not goldens.close(1720, 1720.0) and not goldens.close("hoop", "bending") and goldens.close(None, None)
    assert goldens.close(math.nan, math.nan) and not goldens.close(1.0, math.nan)


def test_timing_figures_are_left_out():
    flat = goldens.flatten({"rebound_speed": 1.0, "wall_time_s": 0.3, "pass_seconds": {"solid": 0.1},
                            "court": {"ball_velocity": [1.0, 2.0]},
                            "modal_participation": [{"frequency_hz": 134.0, "kind": "bending"}], "steps": 3})
    assert flat == {"rebound_speed": 1.0, "court.ball_velocity[0]": 1.0, "court.ball_velocity[1]": 2.0,
                    "modal_participation[0].frequency_hz": 134.0, "modal_participation[0].kind": "bending",
                    "steps": 3}


@pytest.mark.core
def test_update_prints_old_to_new_and_rewrites_only_what_moved(tmp_path):
    path = tmp_path / "goldens.json"
    stale = json.loads(goldens.GOLDENS.read_text())
    golden = stale["shots"]["plate_30"]["summary"]["rebound_speed"]
    stale["shots"]["plate_30"]["summary"]["rebound_speed"] = golden + 0.01
    path.write_text(json.dumps(stale))
    lines = []
    assert goldens.check(["plate_30"], path=path, print_fn=lines.append) == 1
    assert lines[0].startswith("plate_30: differs in 1 keys")
    assert lines[1].startswith(f"  rebound_speed: {golden + 0.01:.12g} -> {golden:.12g} (")
    assert json.loads(path.read_text()) == stale  # a check writes nothing
    assert goldens.check(["plate_30"], update=True, path=path, print_fn=lines.append) == 1
    fresh = json.loads(path.read_text())
    assert fresh["shots"]["plate_30"]["summary"]["rebound_speed"] == golden
    assert fresh["shots"]["plate_5"] == stale["shots"]["plate_5"]
    assert goldens.check(["plate_30"], path=path, print_fn=lines.append) == 0
    assert lines[-1].startswith("plate_30: matches")


def test_only_rejects_an_unknown_shot(capsys):
    with pytest.raises(SystemExit) as e:
        goldens.main(["--only", "lob"])
    assert e.value.code == 2 and "--only: unknown shot 'lob'" in capsys.readouterr().err
