"""The friction trade-off table (feederplan.planning.tradeoff) and the dead-end hints built on it.

Each row is held against ``solve`` on its proved interval (a proof) and against the failure of
``solve`` OPEN_END beyond every end that is not the range's; each end's label is checked against
what it claims (a critical value, a push direction at the cone's edge, the margin at the required
one); and a brute force over a friction grid finds no wider interval for any row's length.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from shared import bundled_part_file, rect_part

from feederplan.cli.main import main
from feederplan.errors import NoPlanError
from feederplan.geometry.tolerance import Tolerance, tolerant_part
from feederplan.mechanics.critical import critical_mu
from feederplan.mechanics.friction import Friction
from feederplan.mechanics.vote import vote_curve
from feederplan.planning.conveyor import JAM_MARGIN
from feederplan.planning.feeder import FeederSpec
from feederplan.planning.solver import shortest_length, solve
from feederplan.planning.tradeoff import (
    CONE_TOL,
    OPEN_END,
    WIDER,
    critical_bands,
    largest_margin,
    tradeoff,
    widest_subrange,
)

MARGIN = math.radians(1.0)
EXACT = Tolerance(0.0, 0.0)
STARTS = 500


def _shortest(part, lo, hi, spec, margin, tolerance):
    """The shortest plan length with the margin over [lo, hi], by the public API (None: none)."""
    from dataclasses import replace

    tp = tolerant_part(part, tolerance)
    fr = Friction(lo) if hi <= lo else Friction(lo, hi)
    s = replace(spec, min_margin=margin)
    if not tp.bounds.exact:
        try:
            return solve(part, fr, s, n_starts=200, n_mu=2, tolerance=tolerance).length
        except NoPlanError:
            return None
    return shortest_length(part, fr, s)


def _check_rows(part, spec, model, t, tolerance):
    spec = spec.with_model(model)
    assert t.spec is not None and t.spec.model == model
    spec = t.spec           # the one kind of design the table keeps (a conveyor's tails and sides chosen)
    vote = vote_curve(tolerant_part(part, tolerance).part)
    tp = tolerant_part(part, tolerance)
    bands = critical_bands(vote, None if tp.bounds.exact else tp.bounds)
    slack = 0.0 if tp.bounds.exact else tp.bounds.tau
    widths = []
    for r in t.rows:
        assert r.mu_lo < r.mu_hi, "never a zero-width interval"
        widths.append(r.width)
        # the row's plan is solved for its proved interval, and proved
        lo, hi = r.proved
        assert (r.plan.friction.mu_lo, r.plan.friction.mu_hi) == (lo, hi)
        assert r.plan.verification.ok and r.plan.verification.method == "proof"
        assert r.plan.length == r.length and r.plan.margin >= MARGIN - 1e-12
        again = solve(part, Friction(lo, hi), _with(spec, max_length=r.length, min_margin=MARGIN), n_starts=STARTS,
                      tolerance=tolerance)
        assert again.length == r.length and again.verification.method == "proof"
        for side, (kind, end) in enumerate(zip(r.limited_by, (r.mu_lo, r.mu_hi))):
            expect_in = lo if side == 0 else hi
            if kind == "range":
                assert end == t.mu_range[side] and expect_in == end
                continue
            assert expect_in == pytest.approx(end + (OPEN_END if side == 0 else -OPEN_END), abs=1e-12)
            # OPEN_END beyond the end no plan of that length keeps the margin
            a, b = (end - OPEN_END, hi) if side == 0 else (r.mu_lo, end + OPEN_END)
            n = _shortest(part, a, b, spec, MARGIN, tolerance)
            assert n is None or n > r.length, f"{part.name} {model} L={r.length}: a plan of {n} beyond {end}"
            if kind == "critical":
                edges = [b0 if side == 1 else b1 for b0, b1 in bands]
                assert min(abs(end - e) for e in edges) < 1e-12, f"{end} is not a critical value"
            elif kind == "cone":
                theta = math.atan(end)
                offs = []
                for st in r.plan.steps:
                    d = st.push_direction if hasattr(st, "push_direction") else st.delta
                    off = abs(abs(d - 0.5 * math.pi) - theta)
                    edges = (0.0, slack) + ((JAM_MARGIN, JAM_MARGIN + slack) if hasattr(st, "beta") else ())
                    offs.append(min(abs(off - e) for e in edges))
                assert min(offs) <= CONE_TOL
            else:
                assert kind == "margin"
                assert r.plan.margin <= MARGIN + math.radians(0.1), (
                    f"{part.name} {model}: a margin end with margin {math.degrees(r.plan.margin):.3f} deg")
    assert all(b > a + WIDER for a, b in zip(widths, widths[1:])), "each row strictly wider than the shorter"
    assert [r.length for r in t.rows] == sorted({r.length for r in t.rows})


def _with(spec, **kw):
    from dataclasses import replace

    return replace(spec, **kw)


@pytest.mark.parametrize("name", ["rectangle", "l-bracket", "thin-l", "right-triangle", "trapezoid", "off-centre",
                                  "hexagon"])
@pytest.mark.parametrize("model", ["push", "conveyor"])
def test_rows_hold_on_their_interval_and_fail_beyond_each_end(name, model):
    pf = bundled_part_file(name)
    t = tradeoff(pf.part, pf.feeder, model, (0.0, 1.0), min_margin=MARGIN, tolerance=EXACT, n_starts=STARTS)
    assert t.rows, t.reason
    _check_rows(pf.part, pf.feeder, model, t, EXACT)


@pytest.mark.parametrize("name,model", [("l-bracket", "push"), ("rectangle", "conveyor")])
def test_rows_of_a_tolerance_class(name, model):
    pf = bundled_part_file(name)
    tol = pf.tolerance_class()
    t = tradeoff(pf.part, pf.feeder, model, (0.0, 1.0), min_margin=MARGIN, tolerance=tol, n_starts=STARTS)
    assert t.rows
    _check_rows(pf.part, pf.feeder, model, t, tol)


def test_exact_ends_of_the_rectangle_are_its_critical_value():
    # 1 push from the critical mu = 0.5 on; 2 pushes everywhere (docs/mechanics.md)
    t = tradeoff(rect_part(), FeederSpec(), "push", (0.0, 1.0), n_starts=STARTS)
    assert [(r.length, r.mu_lo, r.mu_hi, r.limited_by) for r in t.rows] == [
        (1, pytest.approx(0.5, abs=1e-12), 1.0, ("critical", "range")), (2, 0.0, 1.0, ("range", "range"))]
    assert critical_mu(vote_curve(rect_part())).tolist() == pytest.approx([0.5, 2.0])


@pytest.mark.parametrize("name,model", [("l-bracket", "push"), ("thin-l", "push"), ("rectangle", "conveyor")])
def test_no_grid_window_is_wider_than_a_row(name, model):
    """Brute force over a friction grid: no pair of grid values farther apart than a row's width
    has one plan of that row's length (the window search misses no wider interval)."""
    pf = bundled_part_file(name)
    t = tradeoff(pf.part, pf.feeder, model, (0.0, 1.0), min_margin=MARGIN, tolerance=EXACT, n_starts=STARTS)
    grid = np.round(np.linspace(0.0, 1.0, 11), 12)
    spec = t.spec
    for r in t.rows:
        for i, a in enumerate(grid):
            for b in grid[i + 1:]:
                if b - a > r.width + 1e-9:
                    n = _shortest(pf.part, a, b, spec, MARGIN, EXACT)
                    assert n is None or n > r.length, f"{name} {model}: [{a}, {b}] has {n} <= {r.length}"


def test_squeezes_have_no_friction_interval_and_push_grasps_have_one():
    sq = tradeoff(rect_part(), FeederSpec(), "squeeze", (0.0, 1.0))
    assert sq.rows == () and "do not depend on friction" in sq.reason
    grasp = tradeoff(rect_part(), FeederSpec(), "push-grasp", (0.0, 1.0), n_starts=STARTS)
    assert grasp.rows and all(r.width > 0 for r in grasp.rows)


def test_widest_subrange_and_largest_margin():
    rect = rect_part()
    r = widest_subrange(rect, FeederSpec(max_length=1), Friction(0.3, 0.8))
    assert (r.length, r.limited_by) == (1, ("critical", "range"))
    assert solve(rect, Friction(*r.proved), FeederSpec(max_length=1), n_starts=STARTS).length == 1
    m = largest_margin(rect, FeederSpec(), Friction(0.3))
    assert math.degrees(m) == pytest.approx(18.435, abs=1e-3)      # 45 - atan(1/2) deg, the 2-push plan's
    with pytest.raises(NoPlanError):
        solve(rect, Friction(0.3), FeederSpec(min_margin=m + math.radians(0.01)), n_starts=STARTS)
    assert solve(rect, Friction(0.3), FeederSpec(min_margin=m), n_starts=STARTS).margin >= m - 1e-12


def test_dead_ends_name_the_next_step(tmp_path, capsys):
    part = tmp_path / "rect.yaml"
    part.write_text("outline:\n  polygon: [[0, 0], [2, 0], [2, 1], [0, 1]]\n")
    base = ["solve", str(part), "--tolerance", "0", "--com-tolerance", "0"]
    assert main(base + ["--mu", "0.3:0.8", "--max-length", "1"]) == 1
    err = capsys.readouterr().err
    assert "the widest sub-range with one plan is --mu 0.5002:0.8 (1 push; its ends: critical, range)" in err
    assert main(base + ["--mu", "0.5002:0.8", "--max-length", "1"]) == 0       # the hint works
    capsys.readouterr()
    assert main(base + ["--mu", "0.3", "--min-margin", "20"]) == 1
    err = capsys.readouterr().err
    assert "the largest margin a plan keeps here is 18.43 deg (--min-margin 18.43)" in err
    assert main(base + ["--mu", "0.3", "--min-margin", "18.43"]) == 0
    assert len(err.strip().splitlines()) == 1


def test_critical_table_says_what_inside_means(capsys, tmp_path):
    part = tmp_path / "rect.yaml"
    part.write_text("outline:\n  polygon: [[0, 0], [2, 0], [2, 1], [0, 1]]\n")
    assert main(["critical", str(part)]) == 0
    out = capsys.readouterr().out
    assert "inside: stable for at least one push direction strictly inside the cone (the union" in out
    assert "normal: 0.00, 90.00, 180.00, 270.00" in out
