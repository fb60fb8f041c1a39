"""The felt does not fold through itself (validation/surface_fold.py): the check's exact
tests on made-up sheets, and the forehand golden shot, whose felt folds most over the
strings (968 felt-folded contact evaluations), measured frame by frame."""

import numpy as np
import pytest

import tennis
from validation import goldens
from validation.surface_fold import closest_approach, crossings, outer_quads, surface_fold, turned_over


GRID = np.array([[i * 0.5, j * 0.5, 0.0] for j in range(3) for i in range(3)])
QUADS = np.array([[0, 1, 4, 3], [1, 2, 5, 4], [3, 4, 7, 6], [4, 5, 8, 7]])


def _sheets(height: float, push: float):
    """Two unit squares of four quads each, the upper `height` [m] above the lower, moved off
    its grid lines by (0.13, 0.07), its middle node pushed down by `push` [m]."""
    upper = GRID + [0.13, 0.07, height]
    upper[4, 2] -= push
    return np.vstack([GRID, upper]), np.vstack([QUADS, QUADS + 9])


@pytest.mark.parametrize("height", [0.1, 0.3])
def test_a_sheet_pushed_through_another_is_a_crossing(height):
    # the upper sheet's four edges into its middle node pass through the lower sheet, and
    # the lower's four edges out of its middle node through the upper's dimple
    assert crossings(*_sheets(height, push=2 * height)) == 8
    # pushed only to the lower sheet's height less a little: no crossing
    assert crossings(*_sheets(height, push=0.99 * height)) == 0


def test_sheets_apart_do_not_cross_and_their_approach_is_their_distance():
    x, q = np.vstack([GRID, GRID + [0.1, 0.0, 0.25e-3]]), np.vstack([QUADS, QUADS + 9])
    assert crossings(x, q) == 0
    # every node of one sheet lies 0.25 mm over (or under) the other's triangles
    assert closest_approach(x, q) == pytest.approx(0.25e-3, rel=1e-12)
    # beyond the reach: the reach itself
    x[9:, 2] += 5e-3
    assert closest_approach(x, q) == 2e-3


def test_a_quad_folded_back_over_itself_is_turned_over():
    # a node dragged across its quad's diagonal: the quad's triangles on either side of it face
    # against the mean normal of the rest; the sheet's other quads stay as they are
    x = GRID.copy()
    assert turned_over(x, QUADS) == 0
    x[0] = [0.7, 0.7, 0.0]
    assert turned_over(x, QUADS) == 1
    # a corner lifted twice the cell's side: the quad folds steeply along its diagonal, bent but
    # not turned over
    y = GRID.copy()
    y[0, 2] = 1.0
    assert turned_over(y, QUADS) == 0


def test_a_node_does_not_meet_its_own_quads():
    """A lone flat sheet: the quads a node is not a corner of lie a whole cell (0.5) from it."""
    assert closest_approach(GRID, QUADS, reach=1.0) == pytest.approx(0.5, rel=1e-12)


@pytest.mark.slow
def test_the_forehand_felt_folds_over_the_strings_without_touching_itself():
    """Recorded every 40 µs: no frame crosses itself, and the nearest a fold comes is 0.63 mm
    (4.65 mm at rest; a node to a triangle of a quad it is not a corner of)."""
    r = tennis.run({**goldens.SHOTS["forehand"][1], "mesh": goldens.MESH}, record_interval=4e-5)
    quads = outer_quads(r.states.ball_cells, r.states.ball_x[0])
    assert len(quads) == 384, "the default ball's outer surface"
    fold = surface_fold(r.states)
    assert fold["frames_crossed"] == 0 and np.isnan(fold["first_crossed_ms"])
    assert fold["at_rest_mm"] == pytest.approx(4.6466, abs=1e-3)
    assert 0.5 < fold["closest_approach_mm"] < 0.75
