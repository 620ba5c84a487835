"""Tests for the set-based test oracle (tests/oracle.py: breadth-first search on
hand-built models), the gaps of interval unions (feederplan.planning.arcs.free_gaps,
through the oracle's free_cells) and feederplan.planning.actions.unique_orientations."""

from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from oracle import SearchNode, free_cells, shortest_plan

from feederplan.errors import FeederplanError, NoPlanError
from feederplan.planning.actions import ORIENT_TOL, unique_orientations

# ---------------------------------------------------------------------------
# A toy model: states are names, each with a set of "orientations"; the
# transition graph is given explicitly as {state: [(action, next, margin)]}.
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Act:
    name: str
    direction_margin: float = np.inf


class ToyModel:
    """A successor-function model over named states.

    ``sizes[s]`` is the number of orientations still possible in state s;
    a state with one orientation is a goal.
    """

    def __init__(self, sizes, start, graph):
        self.sizes = sizes
        self.start = start          # list of (action, state, margin)
        self.graph = graph          # state -> list of (action, state, margin)
        self.expanded = []

    def initial(self):
        return [(Act(a) if isinstance(a, str) else a, s, m) for a, s, m in self.start]

    def successors(self, state):
        self.expanded.append(state)
        return [(Act(a) if isinstance(a, str) else a, s, m) for a, s, m in self.graph.get(state, [])]

    def key(self, state):
        return state

    def orientations(self, state):
        return list(range(self.sizes[state]))


def actions(node: SearchNode):
    return [n.action.name for n in node.path()]


def states(node: SearchNode):
    return [n.state for n in node.path()]


def chain_model():
    # A(4) -> B(3) -> C(2) -> D(1)
    return ToyModel({"A": 4, "B": 3, "C": 2, "D": 1},
                    [("a", "A", np.inf)],
                    {"A": [("b", "B", 0.5)], "B": [("c", "C", 0.4)], "C": [("d", "D", 0.3)]})


def test_chain_of_four_steps():
    goal = shortest_plan(chain_model(), 10)
    assert goal.depth == 4
    assert actions(goal) == ["a", "b", "c", "d"]
    assert states(goal) == ["A", "B", "C", "D"]
    assert goal.margin == pytest.approx(0.3)      # path minimum
    assert goal.path()[0].parent is None
    assert [n.depth for n in goal.path()] == [1, 2, 3, 4]


def test_chain_exactly_at_max_length():
    assert shortest_plan(chain_model(), 4).depth == 4


def test_chain_too_long_raises_length():
    with pytest.raises(NoPlanError, match=r"at most 3 steps.*2 orientations") as info:
        shortest_plan(chain_model(), 3)
    assert info.value.reason == "length"
    assert isinstance(info.value, ValueError) and isinstance(info.value, FeederplanError)


def test_initial_goal_is_a_one_step_plan():
    m = ToyModel({"G": 1, "A": 2}, [("x", "A", np.inf), ("g", "G", np.inf)], {"A": [("y", "G", 1.0)]})
    goal = shortest_plan(m, 1)
    assert goal.depth == 1 and actions(goal) == ["g"]
    assert m.expanded == []           # nothing expanded when a level-1 goal exists


def test_branch_takes_the_shorter_path():
    # long: A -> B -> C -> G1 (3 more steps); short: A -> E -> G2 (2 more steps)
    m = ToyModel({"A": 5, "B": 4, "C": 3, "E": 2, "G1": 1, "G2": 1},
                 [("a", "A", np.inf)],
                 {"A": [("long", "B", 0.9), ("short", "E", 0.01)],
                  "B": [("b", "C", 0.9)], "C": [("c", "G1", 0.9)],
                  "E": [("e", "G2", 0.01)]})
    goal = shortest_plan(m, 10)
    assert actions(goal) == ["a", "short", "e"]
    assert goal.state == "G2"
    assert goal.margin == pytest.approx(0.01)     # shorter beats a larger margin


def test_shorter_start_among_several_initial_actions():
    m = ToyModel({"A": 3, "B": 2, "C": 2, "G": 1},
                 [("p", "A", np.inf), ("q", "B", np.inf)],
                 {"A": [("x", "C", 1.0)], "C": [("y", "G", 1.0)], "B": [("z", "G", 0.2)]})
    goal = shortest_plan(m, 10)
    assert actions(goal) == ["q", "z"]


def test_max_margin_tie_break_uses_the_path_minimum():
    # Two 3-step plans. Path 1's margins (0.9, 0.1): min 0.1. Path 2's (0.3, 0.3): min 0.3.
    m = ToyModel({"A": 4, "B": 3, "C": 3, "G1": 1, "G2": 1},
                 [("a", "A", np.inf)],
                 {"A": [("to_b", "B", 0.9), ("to_c", "C", 0.3)],
                  "B": [("b_g", "G1", 0.1)], "C": [("c_g", "G2", 0.3)]})
    goal = shortest_plan(m, 10)
    assert actions(goal) == ["a", "to_c", "c_g"]
    assert goal.margin == pytest.approx(0.3)


def test_same_state_reached_twice_keeps_the_better_path():
    # B is reached at depth 2 from A (margin 0.1) and from A2 (margin 0.6).
    m = ToyModel({"A": 3, "A2": 3, "B": 2, "G": 1},
                 [("a", "A", np.inf), ("a2", "A2", np.inf)],
                 {"A": [("x", "B", 0.1)], "A2": [("y", "B", 0.6)], "B": [("z", "G", 0.8)]})
    goal = shortest_plan(m, 10)
    assert actions(goal) == ["a2", "y", "z"]
    assert goal.margin == pytest.approx(0.6)


def test_same_state_from_one_parent_keeps_the_larger_margin():
    m = ToyModel({"A": 3, "G": 1}, [("a", "A", np.inf)],
                 {"A": [("thin", "G", 0.05), ("wide", "G", 0.5), ("mid", "G", 0.2)]})
    goal = shortest_plan(m, 10)
    assert actions(goal) == ["a", "wide"]
    assert goal.margin == pytest.approx(0.5)


def test_direction_margin_breaks_equal_margins():
    m = ToyModel({"A": 3, "G1": 1, "G2": 1}, [("a", "A", np.inf)],
                 {"A": [(Act("low", 0.01), "G1", 0.5), (Act("high", 0.2), "G2", 0.5)]})
    goal = shortest_plan(m, 10)
    assert actions(goal) == ["a", "high"]


def test_one_step_goals_prefer_the_larger_direction_margin():
    m = ToyModel({"G1": 1, "G2": 1}, [(Act("low", 0.1), "G1", np.inf), (Act("high", 0.3), "G2", np.inf)], {})
    assert actions(shortest_plan(m, 10)) == ["high"]


def test_stuck_raises_with_smallest_uncertainty():
    # B has no successors, A only leads back to itself and to B.
    m = ToyModel({"A": 4, "B": 2}, [("a", "A", np.inf)],
                 {"A": [("loop", "A", 1.0), ("b", "B", 1.0)], "B": []})
    with pytest.raises(NoPlanError, match="below 2 orientations") as info:
        shortest_plan(m, 10)
    assert info.value.reason == "stuck"


def test_cycle_terminates():
    # A <-> B forever: visited states are not expanded again.
    m = ToyModel({"A": 3, "B": 2}, [("a", "A", np.inf)],
                 {"A": [("ab", "B", 1.0)], "B": [("ba", "A", 1.0)]})
    with pytest.raises(NoPlanError) as info:
        shortest_plan(m, 50)
    assert info.value.reason == "stuck"
    assert m.expanded == ["A", "B"]


def test_no_initial_action_raises_rolls():
    m = ToyModel({}, [], {})
    with pytest.raises(NoPlanError, match="rolls") as info:
        shortest_plan(m, 10)
    assert info.value.reason == "rolls"


def test_too_many_states():
    sizes = {"A": 5, **{f"S{i}": 3 for i in range(10)}}
    m = ToyModel(sizes, [("a", "A", np.inf)], {"A": [(f"s{i}", f"S{i}", 1.0) for i in range(10)]})
    with pytest.raises(NoPlanError, match="more than 4 states") as info:
        shortest_plan(m, 10, max_states=4)
    assert info.value.reason == "too many states"


# ---------------------------------------------------------------------------
# free_cells
# ---------------------------------------------------------------------------


def _normalised(gaps, period):
    """Gaps as (start mod period, width), sorted."""
    return sorted((round(float(np.mod(g0, period)), 9), round(g1 - g0, 9)) for g0, g1 in gaps)


def test_free_cells_docstring_case():
    assert free_cells(np.array([1.0, 5.0]), np.array([2.0, 5.0]), 6.0) == [(2.0, 5.0), (5.0, 7.0)]


def test_free_cells_empty_is_the_whole_circle():
    assert free_cells(np.array([]), np.array([]), 6.0) == [(0.0, 6.0)]


def test_free_cells_single_interval():
    assert _normalised(free_cells([1.0], [2.0], 6.0), 6.0) == [(2.0, 5.0)]


def test_free_cells_gaps_are_ordered_and_well_formed():
    gaps = free_cells([0.5, 2.0, 4.0], [1.0, 3.0, 4.5], 6.0)
    assert all(g0 < g1 for g0, g1 in gaps)
    assert _normalised(gaps, 6.0) == [(1.0, 1.0), (3.0, 1.0), (4.5, 2.0)]


def test_free_cells_wrap_around_interval():
    # [5, 7] covers [5, 6) and [0, 1); [2, 3] too: free (1, 2) and (3, 5)
    gaps = free_cells([5.0, 2.0], [7.0, 3.0], 6.0)
    assert _normalised(gaps, 6.0) == [(1.0, 1.0), (3.0, 2.0)]


def test_free_cells_negative_start():
    gaps = free_cells([-1.0], [0.5], 6.0)
    assert _normalised(gaps, 6.0) == [(0.5, 4.5)]


def test_free_cells_wrap_merges_with_first_interval():
    # [5, 8] wraps to [0, 2] and overlaps [1, 3]: covered [5, 6) U [0, 3] U [4, 4.5]
    gaps = free_cells([5.0, 1.0, 4.0], [8.0, 3.0, 4.5], 6.0)
    assert _normalised(gaps, 6.0) == [(3.0, 1.0), (4.5, 0.5)]


def test_free_cells_overlapping_and_nested():
    gaps = free_cells([1.0, 1.5, 1.2, 3.0], [2.0, 2.5, 1.3, 3.5], 6.0)
    assert _normalised(gaps, 6.0) == [(2.5, 0.5), (3.5, 3.5)]


@pytest.mark.parametrize("lo, hi", [
    ([0.0], [6.0]),                     # exactly one period
    ([2.0], [9.0]),                     # more than a period
    ([0.0, 2.5], [3.0, 6.1]),           # two overlapping intervals
    ([4.0, 1.0], [7.5, 4.5]),           # one wraps around
    ([5.5, 0.0, 2.0, 4.0], [6.5, 2.0, 4.0, 5.5]),   # touching end to end
])
def test_free_cells_fully_covered_circle(lo, hi):
    assert free_cells(lo, hi, 6.0) == []


def test_free_cells_touching_intervals_leave_no_zero_gap():
    gaps = free_cells([0.0, 1.0], [1.0, 2.0], 6.0)
    assert _normalised(gaps, 6.0) == [(2.0, 4.0)]


@settings(derandomize=True, max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 8), st.sampled_from([1.0, np.pi, 2 * np.pi]))
def test_free_cells_against_a_grid(seed, n, period):
    rng = np.random.default_rng(seed)
    lo = rng.uniform(-2 * period, 2 * period, n)
    hi = lo + rng.uniform(0, 0.4 * period, n)
    gaps = free_cells(lo, hi, period)
    x = np.linspace(0, period, 4001)[:-1]
    d = np.mod(x[:, None] - lo[None, :], period)
    covered = np.any(d <= (hi - lo)[None, :], axis=1)
    in_gap = np.zeros(len(x), bool)
    near_edge = np.zeros(len(x), bool)
    for g0, g1 in gaps:
        assert g0 < g1 <= g0 + period
        t = np.mod(x - g0, period)
        in_gap |= (t > 0) & (t < g1 - g0)
        near_edge |= (np.minimum(t, period - t) < 1e-9) | (np.abs(t - (g1 - g0)) < 1e-9)
    # gaps are disjoint
    total = sum(g1 - g0 for g0, g1 in gaps)
    assert total <= period + 1e-9
    ok = ~near_edge
    assert np.array_equal(in_gap[ok], ~covered[ok])


# ---------------------------------------------------------------------------
# unique_orientations
# ---------------------------------------------------------------------------


def test_unique_orientations_docstring_case():
    assert unique_orientations([0.0, np.pi, 1e-12, 2 * np.pi - 1e-12], np.pi).tolist() == [0.0]


def test_unique_orientations_empty():
    out = unique_orientations([], np.pi)
    assert out.shape == (0,)


def test_unique_orientations_sorted_and_wrapped():
    out = unique_orientations([3.0, -1.0, 7.0, 0.5], 2 * np.pi)
    assert out == pytest.approx(np.sort(np.mod([3.0, -1.0, 7.0, 0.5], 2 * np.pi)))
    assert np.all((out >= 0) & (out < 2 * np.pi))


def test_unique_orientations_merges_within_tolerance_only():
    P = 2 * np.pi
    assert len(unique_orientations([1.0, 1.0 + 0.5 * ORIENT_TOL], P)) == 1
    assert len(unique_orientations([1.0, 1.0 + 10 * ORIENT_TOL], P)) == 2


def test_unique_orientations_cyclic_merge_across_zero():
    P = np.pi / 2
    out = unique_orientations([P - 1e-9, 0.3, 1e-10, 0.3 + P], P)
    assert len(out) == 2
    assert out[0] == pytest.approx(0.0, abs=1e-8)
    assert out[1] == pytest.approx(0.3)


def test_unique_orientations_multiples_of_the_period():
    P = 2 * np.pi / 3
    out = unique_orientations([0.2, 0.2 + P, 0.2 + 2 * P, 0.2 - P, 0.2 + 5 * P], P)
    assert out == pytest.approx([0.2])


def test_unique_orientations_accepts_2d_input():
    out = unique_orientations(np.array([[0.1, 0.2], [0.2, 0.1]]), 1.0)
    assert out == pytest.approx([0.1, 0.2])


@settings(derandomize=True, max_examples=40, deadline=None)
@given(st.lists(st.floats(-20, 20, allow_nan=False), min_size=1, max_size=12),
       st.sampled_from([np.pi / 3, np.pi, 2 * np.pi]))
def test_unique_orientations_properties(values, period):
    out = unique_orientations(values, period)
    assert np.all(out >= 0) and np.all(out < period)
    assert np.all(np.diff(out) > ORIENT_TOL)
    if len(out) > 1:
        assert out[0] + period - out[-1] > ORIENT_TOL     # no pair across zero
    # every input is represented
    d = np.abs(np.mod(np.asarray(values)[:, None] - out[None, :] + period / 2, period) - period / 2)
    assert np.all(d.min(axis=1) <= len(values) * ORIENT_TOL + 1e-12)
    # idempotent
    assert np.array_equal(unique_orientations(out, period), out)
