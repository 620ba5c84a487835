"""The bitmap planner (shifted funnel bitmaps, the seed paper's proposal) against the exact planner."""

import glob
import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from feederplan.bitmaps import bitmap_plan, funnel_bitmap
from feederplan.config import load_part_file
from feederplan.errors import NoPlanError
from feederplan.feeder import FeederSpec
from feederplan.friction import Friction
from feederplan.funnels import push_function
from feederplan.part import make_part
from feederplan.plan import solve
from feederplan.vote import vote_curve

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PARTS = sorted(glob.glob(os.path.join(ROOT, "configs", "parts", "*.yaml")))
FRICTIONS = {"0": Friction(0.0), "0.3": Friction(0.3), "0.2-0.4": Friction(0.2, 0.4)}


def test_funnel_bitmap_is_the_push_function_on_the_grid():
    part = make_part([[0, 0], [40, 0], [30, 15], [8, 15]])
    vote = vote_curve(part)
    tau = np.radians(97.0)
    fb = funnel_bitmap(vote, tau, 720)
    p = push_function(vote, tau)
    h = 2 * np.pi / 720
    expected = np.floor(p(fb.phi) / h + 1e-9).astype(int) % 720
    assert np.array_equal(fb.target, expected)
    # every target cell holds a stable orientation
    assert set(fb.target) == {int(np.floor(s / h + 1e-9)) % 720 for s in p.stable}


def test_a_push_that_rolls_has_no_target():
    fb = funnel_bitmap(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])), np.radians(20), 36)
    assert (fb.target == -1).all()


@pytest.mark.parametrize("path", PARTS, ids=[os.path.basename(p)[:-5] for p in PARTS])
@pytest.mark.parametrize("model", ["push", "conveyor"])
@pytest.mark.parametrize("fr", list(FRICTIONS), ids=list(FRICTIONS))
def test_bitmap_and_exact_planners_agree_on_bundled_parts(path, model, fr):
    part = load_part_file(path).part
    exact = solve(part, FRICTIONS[fr], FeederSpec(model), n_starts=1000)
    grid = bitmap_plan(part, FRICTIONS[fr], FeederSpec(model))
    assert grid.length == exact.length


def random_convex(seed, n):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 2 * np.pi, n))
    return np.c_[rng.uniform(1, 3) * np.cos(t), np.sin(t)] * 10


@settings(derandomize=True, max_examples=12, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(4, 8))
def test_bitmap_never_beats_the_exact_planner_on_random_polygons(seed, n):
    part = make_part(random_convex(seed, n))
    try:
        exact = solve(part, Friction(0.3), FeederSpec("push"), n_starts=1000)
    except NoPlanError:
        with pytest.raises(NoPlanError):
            bitmap_plan(part, Friction(0.3), FeederSpec("push"))
        return
    grid = bitmap_plan(part, Friction(0.3), FeederSpec("push"))
    # the exact planner is optimal; the grid can only miss plans whose margins are below a cell
    assert grid.length >= exact.length
    if exact.length == 1 or exact.margin > np.radians(3):
        assert grid.length == exact.length
