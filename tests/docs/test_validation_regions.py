"""The validation figures of the user pages are those of the committed snapshot
(validation/results/): every `<!-- validation: NAME -->` region re-renders to itself, so a
refreshed snapshot that is not carried into the pages fails here (fix: `python -m
validation.docs`)."""

from __future__ import annotations

import re

import pytest

from validation import docs


@pytest.mark.parametrize("page", docs.pages(), ids=lambda p: str(p.relative_to(docs.REPO)))
def test_regions_match_the_snapshot(page):
    text = page.read_text()
    assert docs.render_text(text, docs.load(), str(page)) == text, (
        f"{page.relative_to(docs.REPO)}: validation figures differ from validation/results/; "
        "run `python -m validation.docs`")


def test_every_region_is_closed_and_every_renderer_is_used():
    used = set()
    for page in docs.pages():
        text = page.read_text()
        opened = re.findall(r"<!-- validation: (\S+) -->", text)
        assert len(opened) == text.count("<!-- /validation -->"), f"{page}: a region is not closed"
        used.update(opened)
    assert used == set(docs.RENDERERS), f"renderers no page uses: {sorted(set(docs.RENDERERS) - used)}"


def test_the_snapshot_holds_every_part():
    assert set(docs.load()) == set(docs.FILES), f"missing in validation/results/: {set(docs.FILES) - set(docs.load())}"


def test_a_changed_figure_shows():
    results = docs.load()
    text = "<!-- validation: ball_rebound -->\n<!-- /validation -->\n"
    rendered = docs.render_text(text, results)
    results["ball"]["ball_rigid_rmse"] += 0.001
    assert docs.render_text(rendered, results) != rendered
    with pytest.raises(KeyError, match="unknown validation region"):
        docs.render_text("<!-- validation: nothing -->\n<!-- /validation -->", results)


def test_the_ball_field_table_follows_the_spec(monkeypatch):
    from tennis.errors import Range
    from tennis.spec import shot

    text = "<!-- validation: ball_surface_fields -->\n<!-- /validation -->\n"
    assert "| `speed` | inbound speed, [2, 80] m/s | 20 |" in docs.render_text(text, {})
    assert "| `ball.preset` | the ball's parameter set: `prince-tour`, `prince-tour-itf` | `prince-tour` |" in (
        docs.render_text(text, {}))
    monkeypatch.setitem(shot.RANGES, "speed", Range(2.0, 90.0, "m/s"))
    assert "| `speed` | inbound speed, [2, 90] m/s | 20 |" in docs.render_text(text, {})
