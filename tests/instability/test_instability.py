"""Tests of trackstab_exact.instability (Secs. 3.2, 5.2–5.4).

Reference values come from tests/reference_values.py (the paper); everything else is checked by a
second, independent route: brute-force dense scans of Im K, the argument principle against the
branch count, complex Newton for the mass-induced frequency q_M itself, and convergence in
precision (15, 30, 50 digits).
"""

from __future__ import annotations

import importlib

import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import trackstab_exact as ts
from trackstab_exact.instability.level_crossing import certify_level_crossing, level_newton_float
from tests.reference_values import CASE3_STABILITY, CASE4_LIMIT, LOW_DAMPING_BRANCHES, TABLE3_RESONANCES

CASE4 = ts.TrackParams.preset("case4").with_damping(CASE4_LIMIT["damping"])
CASE3 = ts.TrackParams.preset("case3").with_damping(CASE3_STABILITY["damping"])


# ----------------------------------------------------------------------------- helpers
def _brute_crossings(params, alpha, n_log=60000, n_local=6000):
    """Sign changes of Im K(0, q) on a dense grid: log-uniform in (1e-7, 60) plus windows of
    width ±30 % around every undamped singular frequency with offsets down to 1e-3·damping."""
    eta = float(max(params.damping))
    parts = [np.geomspace(1e-7, 60, n_log)]
    for qs in ts.singular_frequencies(params, alpha):
        off = np.geomspace(1e-3 * eta * qs, 0.3 * qs, n_local)
        parts += [qs - off, qs + off]
    q = np.unique(np.concatenate(parts))
    q = q[q > 0]
    K = np.concatenate([ts.flexibility(params, float(Fraction(alpha)), q[i:i + 20000], rtol=1e-4)
                        for i in range(0, q.size, 20000)])
    g = np.sign(K.imag)
    idx = np.nonzero(g[1:] != g[:-1])[0]
    return q[idx], q[idx + 1]


def _complex_root(params, alpha, eta_M, q0, iters=60):
    """A root of π − 2ηM q² K(0, q) by complex Newton from q0 (K at complex q by residues)."""
    q = complex(q0)
    for _ in range(iters):
        K, Kq = ts.flexibility(params, alpha, q, derivative=True)
        f = math.pi - 2 * eta_M * q * q * K
        fp = -2 * eta_M * (2 * q * K + q * q * Kq)
        q = q - f / fp
    return q, abs(f)


# ----------------------------------------------------------------------------- input checking
def test_bad_input():
    with pytest.raises(ValueError, match="damped"):
        ts.instability_points(ts.TrackParams.preset("case4"), "0.45")
    with pytest.raises(ValueError, match="alpha"):
        ts.instability_points(CASE4, -1)
    with pytest.raises(ValueError, match="alpha"):
        ts.instability_points(CASE4, float("nan"))
    with pytest.raises(ValueError, match="eta_M"):
        ts.stability(CASE4, "0.45", 0)
    with pytest.raises(ValueError, match="method"):
        ts.stability(CASE4, "0.45", 60, method="guess")
    with pytest.raises(ValueError, match="alpha_range"):
        ts.instability_lines(CASE4, ("0.5", "0.4"), 100)
    with pytest.raises(ValueError, match="digits"):
        ts.instability_points(CASE4, "0.45", digits=0)
    with pytest.raises(ValueError, match="digits"):
        ts.mass_critical_velocity(CASE4, 60, digits=1.5)
    with pytest.raises(ValueError, match="params"):
        ts.instability_points("case4", "0.45")


# ----------------------------------------------------------------------------- completeness
@pytest.mark.parametrize("case,eta,alpha", [("case4", "1e-6", "0.4517"), ("case4", "1e-6", "0.4704"),
                                            ("case3", "1e-5", "0.45822"), ("case1", "1e-10", "0.3801")])
def test_points_match_brute_force_scan(case, eta, alpha):
    P = ts.TrackParams.preset(case).with_damping(eta)
    pts = ts.instability_points(P, alpha)
    lo, hi = _brute_crossings(P, alpha)
    assert len(pts) == len(lo), (pts, lo)
    for p, a, b in zip(pts, lo, hi):
        assert a <= p.q <= b
        K = ts.flexibility(P, float(Fraction(alpha)), p.q)
        assert abs(K.imag) <= 1e-8 * abs(K)
        assert p.eta_M == pytest.approx(math.pi / (2 * p.q ** 2 * K.real), rel=1e-8)
    # flags: non-physical points are kept, not dropped
    assert all(p.physical == (p.eta_M > 0) for p in pts)


def test_points_fields_and_table():
    pts = ts.instability_points(CASE4, "0.4517")
    assert [round(p.q, 6) for p in pts] == [0.003222, 0.006666, 0.009882]
    assert [p.physical for p in pts] == [True, False, True]
    assert pts.q_max >= 2.0 and pts.n_samples > 100
    text = str(pts)
    assert "eta_M" in text and "0.4517" in text
    assert len(pts.to_records()) == 3
    # slope along the branch from implicit differentiation vs a finite difference of the scan
    p2 = ts.instability_points(CASE4, "0.45171")
    fd = (p2[2].q - pts[2].q) / 1e-5
    assert pts[2].dq_dalpha == pytest.approx(fd, rel=1e-3)


def test_points_precision_mode_converges():
    vals = {}
    for d in (15, 30, 50):
        pts = ts.instability_points(CASE4, "0.4517", digits=d)
        vals[d] = [p.q for p in pts]
        assert all(isinstance(p.q, mpmath.mpf) for p in pts)
    for a, b, c in zip(vals[15], vals[30], vals[50]):
        assert abs(a - c) <= 10 ** -15 * abs(c)
        assert abs(b - c) <= 10 ** -30 * abs(c)


# ----------------------------------------------------------------------------- reference values
def test_case4_stable_unstable_and_sign_convention():
    eM = CASE4_LIMIT["eta_M"]
    assert ts.stability(CASE4, CASE4_LIMIT["stable"], eM) == 0
    assert ts.stability(CASE4, CASE4_LIMIT["unstable"], eM) == 2
    assert ts.stability(CASE4, CASE4_LIMIT["stable"], eM, method="branches") == 0
    assert ts.stability(CASE4, CASE4_LIMIT["unstable"], eM, method="branches") == 2
    # the root of π − 2ηM q² K that crosses the real axis there, found independently
    pts = {a: ts.instability_points(CASE4, a) for a in (CASE4_LIMIT["stable"], CASE4_LIMIT["unstable"])}
    q_st, f1 = _complex_root(CASE4, float(CASE4_LIMIT["stable"]), eM, pts[CASE4_LIMIT["stable"]][2].q + 1e-9j)
    q_un, f2 = _complex_root(CASE4, float(CASE4_LIMIT["unstable"]), eM, pts[CASE4_LIMIT["unstable"]][2].q)
    assert f1 < 1e-10 and f2 < 1e-10
    assert q_st.imag > 0 > q_un.imag  # Im q_M < 0 is growth e^{iqτ}: unstable
    # N = 2 Σ −sign(d Im K/dq) over 0 < ηM_k < ηM: the crossing has sign −1
    assert pts[CASE4_LIMIT["unstable"]][2].sign == -1
    assert pts[CASE4_LIMIT["unstable"]].unstable_count(eM) == 2


def test_case4_limit_all_15_digits_and_precision_convergence():
    eM = Fraction(CASE4_LIMIT["eta_M"])
    p = ts.instability_points(CASE4, "0.45171")[2]
    a1, q1 = level_newton_float(CASE4, eM, 0.45171, p.q)
    res = {d: certify_level_crossing(CASE4, eM, a1, q1, digits=d) for d in (15, 30, 50)}
    ref = CASE4_LIMIT["alpha"]                   # 0.451710491628607, printed (truncated) digits
    for d, c in res.items():
        with mpmath.workdps(d + 10):
            assert mpmath.nstr(c.alpha, 20, strip_zeros=False).startswith(ref), (d, c.alpha)
        # a proven error bound, and tighter than the digits asked for
        assert 0 < c.alpha_err < 10.0 ** -(d + 2) * float(c.alpha)
        assert c.dN == 2  # the root enters the lower half plane as α grows (stable → unstable)
    # the enclosures are nested-consistent: each lies within the others' bounds
    for d in (15, 30):
        assert abs(res[d].alpha - res[50].alpha) <= res[d].alpha_err + res[50].alpha_err
    # the float Newton (a different code path: float residues) agrees to ~1e-13
    assert abs(a1 - float(res[50].alpha)) < 1e-12


@pytest.mark.parametrize("digits", [0, -1, 2.5, 15.0, "15", 4986])
def test_certify_level_crossing_checks_digits(digits):
    """digits is checked first (core.checks.check_digits, at most 5000 − 15 since the work runs at
    digits + 15): digits = 0 is refused before the work starts, never deep inside ("alpha must be a ball of positive numbers")."""
    with pytest.raises(ValueError, match=r"^digits must be an integer between 1 and 4985"):
        certify_level_crossing(CASE4, 60, 0.4517, 0.1, digits=digits)


def test_case3_stability_reference():
    eM = CASE3_STABILITY["eta_M"]
    assert ts.stability(CASE3, CASE3_STABILITY["stable"], eM) == 0
    assert ts.stability(CASE3, CASE3_STABILITY["unstable"], eM) > 0
    assert ts.stability(CASE3, CASE3_STABILITY["stable"], eM, method="branches") == 0
    assert ts.stability(CASE3, CASE3_STABILITY["unstable"], eM, method="branches") > 0


def test_narrow_unstable_interval_below_the_paper_limit():
    """Case 4, η = 1e-6, ηM = 60: below [0.4517104916…, …) there is an unstable interval
    [0.4470822778…, 0.4471024400…] of width 2e-5 (a dip of the main branch); its inside is
    unstable by the argument principle, by the branch count and by the growing root q_M found by
    complex Newton; both ends are level crossings solved to 30 digits."""
    eM = CASE4_LIMIT["eta_M"]
    mid = Fraction("0.44709")
    p = min(ts.instability_points(CASE4, mid), key=lambda x: abs(x.eta_M - eM))
    assert p.eta_M < eM and p.sign == -1
    q, f = _complex_root(CASE4, float(mid), eM, p.q)
    assert f < 1e-10 and q.imag < 0
    assert ts.stability(CASE4, mid, eM) == 2
    assert ts.stability(CASE4, "0.44706", eM) == 0 and ts.stability(CASE4, "0.44712", eM) == 0
    ends = []
    for a0 in ("0.44708", "0.44710"):
        p = min(ts.instability_points(CASE4, a0), key=lambda x: abs(x.eta_M - eM))
        a1, q1 = level_newton_float(CASE4, eM, float(Fraction(a0)), p.q)
        ends.append(certify_level_crossing(CASE4, Fraction(eM), a1, q1, digits=30).alpha)
    assert mpmath.nstr(ends[0], 15) == "0.447082277833485"
    assert mpmath.nstr(ends[1], 15) == "0.447102440003711"


@pytest.mark.slow
def test_unstable_intervals_and_critical_velocity_in_a_window():
    eM = CASE4_LIMIT["eta_M"]
    iv = ts.unstable_intervals(CASE4, eM, ("0.446", "0.4525"), digits=15, progress=False,
                               executor="serial")
    assert iv.checked
    assert len(iv) == 2
    (a0, b0, n0), (a1, b1, n1) = [(x.alpha_lo, x.alpha_hi, x.N) for x in iv]
    assert mpmath.nstr(a0, 15) == "0.447082277833485" and mpmath.nstr(b0, 15) == "0.447102440003711"
    assert mpmath.nstr(a1, 20).startswith(CASE4_LIMIT["alpha"])
    assert b1 == Fraction("0.4525") and n0 == n1 == 2
    r = ts.mass_critical_velocity(CASE4, eM, ("0.44", "0.46"), digits=15)
    assert mpmath.nstr(r.alpha, 15) == "0.447082277833485"
    assert r.unstable_components == 2


def test_a_crossing_whose_arc_bulges_beyond_both_samples_in_q_is_solved():
    """Near Case 3 (κp 0.025, κb 2.5, damping 1e-4) the branch crosses ηM = 60 between two traced
    samples at a q above both (the arc bulges in q): the crossing, solved from the branch's
    point between the samples, is this one (α between the samples), not a step to another."""
    from trackstab_exact.instability.crossings import solve_level_crossing

    P = ts.TrackParams.preset("case3").with_damping("1e-4").with_(kappa_p=Fraction("0.025"),
                                                                  kappa_b=Fraction("2.5"))
    inside, outside = (0.4130742461257049, 0.013784524615600724), (0.41284811485617695, 0.013786828716771816)
    r = solve_level_crossing(P, 60.0, inside, outside)
    assert r is not None and outside[0] < r[0] < inside[0]
    assert r[1] > max(inside[1], outside[1]) + abs(inside[1] - outside[1])  # beyond the samples' q-window
    c = certify_level_crossing(P, 60, *r, digits=12)
    assert abs(float(c.alpha) - r[0]) <= 1e-12 and c.dN == 2


def test_the_onset_is_the_same_from_a_wider_chunk():
    """The mass CV of that track from a chunk starting below the bulging crossing equals the one
    from a chunk that starts next to it."""
    P = ts.TrackParams.preset("case3").with_damping("1e-4").with_(kappa_p=Fraction("0.025"),
                                                                  kappa_b=Fraction("2.5"))
    near = ts.mass_critical_velocity(P, 60, ("0.4", "0.45"), digits=12, executor="serial")
    ts.clear_caches()
    wide = ts.mass_critical_velocity(P, 60, ("0.35", "0.45"), digits=12, executor="serial")
    assert wide.complete and near.complete
    assert abs(wide.alpha - near.alpha) <= wide.alpha_err + near.alpha_err


def test_a_fold_where_two_singular_frequencies_cross_is_traced():
    """Case 1 with κp 0.191, κb 7.815 at damping 1e-4, ηM = 9.8: two singular frequencies cross
    at α ≈ 0.74378 and the branch folds twice (an S) between the ladder's slices, about 1e-4
    wide in α; ηM leaves the window there and comes back.  The traces follow the fold (no step
    over it, with the chord's midpoint on the far arm): the mass CV of the chunk is complete,
    and the stable gap is the same with the slices twice as dense."""
    P = ts.TrackParams.preset("case1").with_damping("1e-4").with_(kappa_p=Fraction("0.191"),
                                                                  kappa_b=Fraction("7.815"))
    m = ts.mass_critical_velocity(P, "9.8", ("0.65", "0.75"), digits=12, executor="serial")
    assert m.complete and m.unstable_components == 2
    coarse, fine = [ts.unstable_intervals(P, "9.8", ("0.65", "0.75"), digits=12, executor="serial",
                                          slice_step=step) for step in ("0.01", "0.005")]
    for u in (coarse, fine):
        assert u.checked and u.complete
        assert [i.N for i in u] == [2, 2]
        gap = (float(u.intervals[0].alpha_hi), float(u.intervals[1].alpha_lo))
        assert 0.7435 < gap[0] < gap[1] < 0.745  # the stable gap at the fold
        assert abs(u.intervals[0].alpha_lo - m.alpha) <= u.intervals[0].lo_err + m.alpha_err
    for a, b in zip(coarse, fine):
        assert abs(a.alpha_lo - b.alpha_lo) <= a.lo_err + b.lo_err
        assert abs(a.alpha_hi - b.alpha_hi) <= a.hi_err + b.hi_err


def test_a_troubled_chunk_is_searched_again_with_finer_slices(monkeypatch):
    """Without the step limit near other branch points the trace steps over the fold of the track
    above and the chunk's counts disagree: the chunk is searched again with the slice step
    halved, and the result — the same crossing — says so in its completeness text."""
    from trackstab_exact.instability.continuation import Tracer

    P = ts.TrackParams.preset("case1").with_damping("1e-4").with_(kappa_p=Fraction("0.191"),
                                                                  kappa_b=Fraction("7.815"))
    ref = ts.mass_critical_velocity(P, "9.8", ("0.65", "0.75"), digits=12, executor="serial")
    assert "searched again" not in ref.completeness
    ts.clear_caches()
    monkeypatch.setattr(Tracer, "approach_cap", lambda self, e, t: math.inf)
    m = ts.mass_critical_velocity(P, "9.8", ("0.65", "0.75"), digits=12, executor="serial")
    assert m.complete and m.completeness.endswith("[0.65, 0.75] with slices every 0.005")
    assert abs(m.alpha - ref.alpha) <= m.alpha_err + ref.alpha_err
    ts.clear_caches()
    monkeypatch.setattr("trackstab_exact.instability.critical.CHUNK_REFINEMENTS", 0)
    with pytest.raises(ts.IncompleteResultError, match="counts disagree"):
        ts.mass_critical_velocity(P, "9.8", ("0.65", "0.75"), digits=12, executor="serial")


def test_a_shallow_dip_below_the_level_between_sparse_samples_is_counted_where_it_crosses():
    """Case 3 with κp 0.0123, κb 2.524 at damping 1e-3, ηM = 47.3: a branch dips 0.3 % below
    the level for 6·10⁻⁴ in α, with three traced samples there; its level points interpolated
    from them lie 3·10⁻⁴ inside the certified crossings.  The branch formula counts N between
    the solved crossings (as the argument principle does): the mass CV is complete, and the
    intervals are the same with the slices twice as dense."""
    P = ts.TrackParams.preset("case3").with_damping("1e-3").with_(kappa_p=Fraction("0.0123"),
                                                                  kappa_b=Fraction("2.524"))
    m = ts.mass_critical_velocity(P, "47.3", ("0.35", "0.45"), digits=12, executor="serial")
    assert m.complete
    coarse, fine = [ts.unstable_intervals(P, "47.3", ("0.35", "0.45"), digits=12, executor="serial",
                                          slice_step=step) for step in ("0.01", "0.005")]
    for u in (coarse, fine):
        assert u.checked and u.complete and [i.N for i in u] == [2, 2]
        assert abs(u.intervals[0].alpha_lo - m.alpha) <= u.intervals[0].lo_err + m.alpha_err
    for a, b in zip(coarse, fine):
        assert abs(a.alpha_lo - b.alpha_lo) <= a.lo_err + b.lo_err
        assert abs(a.alpha_hi - b.alpha_hi) <= a.hi_err + b.hi_err


def test_a_loop_whose_seed_lies_at_its_fold_is_traced_once():
    """Case 2 with κp 0.1683, κb 3.788 at damping 1e-4: a closed branch of Im K = 0 for α in
    (0.691997, 0.70346), its seed on a ladder slice at the loop's fold (where a step's crossing of
    the seed's slice is not matched): the trace closes when it crosses two slice points in a row
    that it crossed in a row a tour before, and the loop is one curve — the branch formula counts it once, as the argument
    principle does."""
    P = ts.TrackParams.preset("case2").with_damping("1e-4").with_(kappa_p=Fraction("0.1683"),
                                                                  kappa_b=Fraction("3.788"))
    u = ts.unstable_intervals(P, "228.1", ("0.68", "0.71"), digits=12, executor="serial")
    assert u.checked and u.complete
    inside = [b for b in u.lines.branches if b.alpha_min < 0.698 < b.alpha_max]
    assert len(inside) == 2  # the branch from below, and the loop's part in the window
    assert u.lines.unstable_count(0.698, 228.1) == ts.stability(P, "0.698", "228.1").N


def test_a_branch_past_the_ladder_of_a_crossing_is_not_closed_as_a_loop():
    """Case 1 with κp 0.1795, κb 5.52 at damping 1e-8, ηM = 7: a branch runs from the window's
    top at α = 0.665531 past the ladder slices of a crossing of singular frequencies at
    α ≈ 0.6995555, where the points of neighbouring rungs lie so close in q that the trace is
    matched to one slice point twice (rungs 9, 8, 8, 9).  That is no tour: the branch is traced
    whole, and the search and the intervals give the onset that a window without that slice
    arrangement gives."""
    P = ts.TrackParams.preset("case1").with_damping("1e-8").with_(kappa_p=Fraction("0.1795"),
                                                                  kappa_b=Fraction("5.52"))
    u = ts.unstable_intervals(P, 7, ("0.65", "0.75"), digits=12, executor="serial")
    v = ts.unstable_intervals(P, 7, ("0.66", "0.74"), digits=12, executor="serial")
    assert u.checked and u.complete and v.checked and v.complete
    assert [iv.N for iv in u.intervals] == [iv.N for iv in v.intervals] == [2, 4]
    first = u.intervals[0]
    assert first.lo_err > 0  # a certified crossing, not the range's start
    assert abs(first.alpha_lo - v.intervals[0].alpha_lo) <= first.lo_err + v.intervals[0].lo_err
    assert abs(float(first.alpha_lo) - 0.665531273008) < 1e-11
    assert not any(b.closed for b in u.lines.branches)


def _joiner_with_a_stalled_curve():
    """A Joiner holding one curve of 10 samples (α = 0.30 … 0.39) whose start ended at the step
    limit, owning the slice points (j, 0) at its samples 2, 4, 6, 8."""
    from trackstab_exact.instability.continuation import TraceSample
    from trackstab_exact.instability.joining import Joiner, _Curve

    J = object.__new__(Joiner)
    S = [TraceSample(0.30 + 0.01 * i, 0.1, 1.0, 1, 0j) for i in range(10)]
    J.curves = [_Curve(S, ("max_steps", "q->0"), (0.30, 0.39), False)]
    J.owner = {(j, 0): (0, 2 * j) for j in range(1, 5)}
    return J, S


def _seed_trace(joined):
    from trackstab_exact.instability.joining import _SeedTrace

    st = _SeedTrace((9, 0), 1)
    st.joined.update(joined)
    return st


def test_a_piece_met_by_both_ends_inside_a_stalled_curve_leaves_it_whole():
    """A short trace whose two ends both met a curve traced before, between that curve's ends,
    is a piece of it traced again: it is dropped, and the curve keeps its samples and its
    unresolved end (the piece once replaced everything before the point it met, unresolved end
    included — the branch on (0.34, 0.59) of Case 2 with κp 0.0101, κb 4.671 at damping 1e-8
    was lost that way, and ηM = 133.3 counted N = 0 where it is 2)."""
    from trackstab_exact.instability.continuation import TraceSample
    from trackstab_exact.instability.joining import _Curve

    J, S = _joiner_with_a_stalled_curve()
    piece = _Curve([TraceSample(0.355, 0.1, 1.0, 1, 0j), TraceSample(0.36, 0.1, 1.0, 1, 0j)],
                   ("joined", "joined"), (0.355, 0.36), False)
    assert J._glue(_seed_trace({"f": (0, 6), "b": (0, 4)}), piece, {(9, 0): 0}) is True
    assert J.curves[0].samples == S and J.curves[0].ends == ("max_steps", "q->0")


def test_a_trace_through_the_gap_of_a_stalled_curve_is_glued_at_its_first_point():
    from trackstab_exact.instability.continuation import TraceSample
    from trackstab_exact.instability.joining import _Curve

    J, S = _joiner_with_a_stalled_curve()
    beyond = [TraceSample(0.25 + 0.01 * i, 0.1, 1.0, 1, 0j) for i in range(7)]  # up to α = 0.31
    other = _Curve(beyond, ("alpha_min", "joined"), (0.25, 0.31), False)
    assert J._glue(_seed_trace({"f": (0, 2)}), other, {(9, 0): 0}) is True
    glued = J.curves[0]
    assert glued.ends == ("alpha_min", "q->0")
    assert glued.samples == beyond + S[3:]
    # met between its ends (not at its first point past the unresolved end): no glue
    J, S = _joiner_with_a_stalled_curve()
    assert J._glue(_seed_trace({"f": (0, 6)}), other, {(9, 0): 0}) is False
    assert J.curves[0].samples == S and J.curves[0].ends[0] == "max_steps"


@pytest.mark.slow
def test_a_stalled_branch_met_in_the_middle_keeps_its_part():
    P = ts.TrackParams.preset("case2").with_damping("1e-8").with_(kappa_p=Fraction("0.0101"),
                                                                  kappa_b=Fraction("4.671"))
    u = ts.unstable_intervals(P, "133.3", ("0.05", "1"), digits=12, executor="serial")
    assert u.checked and u.complete
    assert [iv.N for iv in u.intervals][:4] == [2, 2, 4, 2]
    assert abs(float(u.intervals[2].alpha_lo) - 0.339549471456) < 1e-11


def test_a_restart_at_the_tip_of_a_hairpin_keeps_the_orientation_of_the_walk():
    """A Table 2 track (Case 3 with μs 1.184, μb 15.5, κp 87.35, κb 0.1938, ηs 4.504) at damping
    1e-6: a branch turns at α = 0.52695024 within 1.4e-7 of a singular frequency (a hairpin, its
    arms 3e-7 apart at α = 0.5267).  The trace restarts at the tip; there a fresh tangent compared
    in the (α, q) plane pointed back along the arm it came on, and the arm traced twice was one
    closed curve (N = 8 by the branches against 6 by the argument principle).  The walk's
    orientation sign(Δα)·sign(Im ∂K/∂q) decides: the trace goes on along the other arm."""
    P = ts.TrackParams.preset("case3").with_damping("1e-6").with_(
        mu_s=Fraction("1.184"), mu_b=Fraction("15.5"), kappa_p=Fraction("87.35"),
        kappa_b=Fraction("0.1938"), eta_s=Fraction("4.504"))
    u = ts.unstable_intervals(P, "162.3", ("0.52", "0.53"), digits=12, executor="serial")
    assert u.checked and u.complete
    assert [iv.N for iv in u.intervals] == [2, 4, 6, 4]
    assert not any(b.closed for b in u.lines.branches)


def _hairpin_track():
    """A Table 2 track at damping 1e-8 (Case 3 with μs 4.844, μb 7.362, κp 0.06526, κb 0.1581,
    ηs 48.69): a branch folds at α = 0.942671 within 6e-6 of a singular frequency, its arms
    straddling it 1e-9 apart; the trace passes the fold in one step (the arc is near-straight in
    the tracer's coordinates), and the level ηM = 1.9 crosses it at α = 0.9426746, beyond both
    samples of that step by 4e-6 in α while they are 1.7e-7 apart in q."""
    return ts.TrackParams.preset("case3").with_damping("1e-8").with_(
        mu_s=Fraction("4.844"), mu_b=Fraction("7.362"), kappa_p=Fraction("0.06526"),
        kappa_b=Fraction("0.1581"), eta_s=Fraction("48.69"))


def test_a_crossing_past_a_fold_within_one_step_is_solved():
    from trackstab_exact.instability.crossings import solve_level_crossing

    inside, outside = (0.9426838733814976, 0.37502550120347405), (0.9426812982137125, 0.37502566805200555)
    r = solve_level_crossing(_hairpin_track(), 1.9, inside, outside)
    assert r is not None
    assert abs(r[0] - 0.9426746450) < 1e-9 and abs(r[1] - 0.3750260974) < 1e-9
    assert r[0] < min(inside[0], outside[0]) - 4e-6  # beyond both samples in α


@pytest.mark.slow
def test_the_intervals_past_a_fold_within_one_step_are_checked():
    u = ts.unstable_intervals(_hairpin_track(), "1.9", ("0.9", "0.95"), digits=12, executor="serial")
    assert u.checked and u.complete
    assert [iv.N for iv in u.intervals] == [2, 4]
    assert abs(float(u.intervals[1].alpha_lo) - 0.942674645047) < 1e-11


def test_a_diverging_newton_step_of_a_trace_is_no_point():
    """Case 2 with κp 0.0696, κb 1.852 at damping 1e-3, ηM = 1.9: a Newton step of a slice
    crossing in v = asinh((q − Re q_b)/|Im q_b|) diverges (q would overflow): no point there,
    the crossing is matched otherwise, and the intervals are checked."""
    from trackstab_exact.instability.continuation import Tracer
    from trackstab_exact.instability.settings import S_ALPHA

    P = ts.TrackParams.preset("case2").with_damping("1e-3").with_(kappa_p=Fraction("0.0696"),
                                                                  kappa_b=Fraction("1.852"))
    tr = Tracer(P, 0.5, 1.0, 1e3)
    ref = tr.make_ref(0.9, 0.05)
    assert tr.ev(0.9 / S_ALPHA, 800.0, ref) is None and tr.ev(0.9 / S_ALPHA, -800.0, ref) is None
    u = ts.unstable_intervals(P, "1.9", ("0.5", "1"), digits=12, executor="serial")
    assert u.checked and u.complete


# ----------------------------------------------------------------------------- argument principle
@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(a=st.floats(0.30, 0.80), logeta=st.floats(0.0, 4.0))
def test_stability_count_equals_branch_count(a, logeta):
    P = ts.TrackParams.preset("case4").with_damping("1e-4")
    alpha = Fraction(round(a, 5)).limit_denominator(10 ** 5)
    eM = Fraction(round(10 ** logeta, 3)).limit_denominator(1000)
    pts = ts.instability_points(P, alpha)
    if any(abs(p.eta_M - float(eM)) < 1e-6 * float(eM) for p in pts):
        return  # on the boundary
    assert ts.stability(P, alpha, eM) == pts.unstable_count(eM)


# ----------------------------------------------------------------------------- lines
def test_lines_small_window_consistent():
    L = ts.instability_lines(CASE4, ("0.446", "0.453"), 1000, executor="serial", progress=False)
    assert L.unmatched == 0
    assert not any("stalled" in b.ends for b in L)
    # the main branch through the Case 4 limit and the closed-loop finger below it
    assert L.n_branches >= 2
    for a, e in [("0.4518", 60), ("0.447", 100), ("0.452", 30), ("0.4485", 200), ("0.44709", 60)]:
        assert L.unstable_count(a, e) == ts.stability(CASE4, a, e)
    text = str(L)
    assert "eta_M_min" in text
    rows = L.sample_records()
    assert rows and set(rows[0]) == {"branch", "alpha", "q", "eta_M", "sign_dImK_dq"}


def test_lines_executor_and_progress(tmp_path):
    import concurrent.futures as cf

    slices = importlib.import_module("trackstab_exact.instability.slices")
    slices._SCANNED.clear()  # (scans are reused within a process: make both runs scan)
    with cf.ProcessPoolExecutor(2) as ex:  # (threads: python-flint precision is process-global)
        L1 = ts.instability_lines(CASE4, ("0.46", "0.48"), 1e4, executor=ex, progress=False)
    assert len(slices._SCANNED) >= len(L1.slices)
    slices._SCANNED.clear()
    L2 = ts.instability_lines(CASE4, ("0.46", "0.48"), 1e4, executor="serial", progress=False)
    assert L1.n_branches == L2.n_branches
    for b1, b2 in zip(L1, L2):
        assert b1.alpha_min == pytest.approx(b2.alpha_min) and b1.eta_M_min == pytest.approx(b2.eta_M_min)


# ----------------------------------------------------------------------------- classification
def _synthetic_lines(branches, damping="1e-4"):
    P = ts.TrackParams.preset("case1").with_damping(damping)
    return ts.InstabilityLines(P, (Fraction(1, 10), Fraction(5)), 1e4, tuple(branches), ())


def _br(a, e, ends):
    return ts.InstabilityBranch(np.array(a, float), np.array(a, float) * 0.01, np.array(e, float),
                                -np.ones(len(a), int), False, ends, (a[0], a[-1]))


def test_classify_regular_and_irregular():
    res = [(0.151, "CV"), (0.152, "FCV"), (0.627, "CV"), (0.851, "FCV"), (4.244, "CV")]
    assert [r[0] for r in res] == [x[0] for x in TABLE3_RESONANCES["case1"]]
    good = _synthetic_lines([_br([0.2, 0.3, 0.5], [1e4, 50, 1e4], ("eta_M_max", "eta_M_max")),
                             _br([0.7, 1.0, 3.0], [1e4, 80, 9e3], ("q->0", "eta_M_max")),
                             _br([4.5, 4.8, 5.0], [1e4, 30, 10], ("eta_M_max", "alpha_max"))])
    c = ts.classify(good, res)
    assert c.kind == "regular" and c.failed == () and c.regular
    bad = _synthetic_lines([_br([0.2, 0.3, 0.5], [1e4, 50, 1e4], ("eta_M_max", "eta_M_max")),
                            _br([0.3, 0.4, 0.45], [1e4, 60, 1e4], ("eta_M_max", "K->0")),
                            _br([0.5, 0.7, 1.0], [1e4, 40, 1e4], ("eta_M_max", "eta_M_max"))])
    c = ts.classify(bad, res)
    assert c.kind == "irregular" and {"i", "ii"} <= set(c.failed)
    # (iii): a lower damping level above a higher one
    hi_d = _synthetic_lines([_br([0.2, 0.3, 0.5], [1e4, 50, 1e4], ("eta_M_max", "eta_M_max"))], "1e-2")
    lo_d = _synthetic_lines([_br([0.2, 0.3, 0.5], [1e4, 80, 1e4], ("eta_M_max", "eta_M_max"))], "1e-4")
    assert "iii" in ts.classify([hi_d, lo_d], res).failed
    ok_lo = _synthetic_lines([_br([0.2, 0.3, 0.5], [1e4, 30, 1e4], ("eta_M_max", "eta_M_max"))], "1e-4")
    assert "iii" not in ts.classify([hi_d, ok_lo], res).failed
    with pytest.raises(ValueError):
        ts.classify(good, [(0.152, "FCV")])


# ----------------------------------------------------------------------------- plots and CLI
def test_plots(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from trackstab_exact import plotting

    L = ts.instability_lines(CASE4, ("0.46", "0.48"), 1e4, executor="serial", progress=False)
    fig = plotting.plot_instability_lines([L], [(0.437, "CV"), (0.442, "FCV"), (0.456, "CV")], pcv=[0.293])
    fig.savefig(tmp_path / "lines.png")
    fig = plotting.plot_qm(L)
    fig.savefig(tmp_path / "qm.png")
    assert (tmp_path / "lines.png").stat().st_size > 1000


def test_cli_instability(tmp_path, capsys):
    from trackstab_exact.cli import main

    out = tmp_path / "l.csv"
    rc = main(["instability", "--preset", "case4", "--damping", "1e-6", "--alpha", "0.46", "0.48",
               "--eta-max", "1e4", "--serial", "--quiet", "--csv", str(out)])
    assert rc == 0
    assert "branches" in capsys.readouterr().out
    assert out.read_text().startswith("branch,alpha,q,eta_M")


# ----------------------------------------------------------------------------- slow: the paper's cases
@pytest.mark.slow
def test_mass_critical_velocity_15_and_30_digits_agree():
    r15 = ts.mass_critical_velocity(CASE4, 60, digits=15)
    r30 = ts.mass_critical_velocity(CASE4, 60, digits=30)
    assert mpmath.nstr(r15.alpha, 15) == mpmath.nstr(r30.alpha, 15) == "0.447082277833485"
    assert abs(r15.alpha - r30.alpha) < mpmath.mpf(10) ** -15


@pytest.mark.slow
def test_track_preset_one_branch_above_cv():
    P = ts.TrackParams.preset("track")
    L = ts.instability_lines(P, ("0.3", "2.0"), 1e4, progress=False)
    cv = float(ts.critical_velocities(P.undamped_copy(), digits=15)[0].alpha)
    assert cv == pytest.approx(0.983, abs=5e-4)
    assert L.n_branches == 1
    assert L[0].alpha_min > cv - 0.02  # the branch lies in the region of the CV (Fig. 6)


@pytest.mark.slow
@pytest.mark.parametrize("case,eta", [("case3", "1e-4"), ("case3", "1e-5"), ("case4", "1e-4"), ("case4", "1e-6")])
def test_low_damping_lines_consistent(case, eta):
    """Figs. 18–19 windows (α ∈ [0.25, 0.8], ηM ≤ 1e4): every traced sample is on Im K = 0, no
    continuation stalls, every slice crossing matches a scanned point, and the branch picture
    gives the same unstable count as the argument principle at random points.  (The paper's
    counts, LOW_DAMPING_BRANCHES, are set next to ours in Figs. 18-19 and the notebooks; docs/errata.md
    says why they differ: the paper's windows are not given.)"""
    P = ts.TrackParams.preset(case).with_damping(eta)
    L = ts.instability_lines(P, ("0.25", "0.8"), 1e4, progress=False)
    assert LOW_DAMPING_BRANCHES[case][eta][0] >= 1
    assert L.unmatched == 0
    assert not any(e == "stalled" for b in L for e in b.ends)
    rng = np.random.default_rng(5)
    for b in L:
        for i in rng.choice(len(b), size=min(5, len(b)), replace=False):
            if b.eta_M[i] in (L.eta_M_max,):  # interpolated window-edge points
                continue
            K = ts.flexibility(P, float(b.alpha[i]), float(b.q[i]))
            assert abs(K.imag) < 1e-7 * abs(K)
    for _ in range(4):
        a = Fraction(round(rng.uniform(0.3, 0.78), 5)).limit_denominator(10 ** 5)
        e = Fraction(round(10 ** rng.uniform(0, 4), 2)).limit_denominator(100)
        assert L.unstable_count(a, e) == ts.stability(P, a, e)


def test_case1_sudden_jump_at_low_damping():
    """Fig. 17 (Case 1): at η = 1e-10 a new interval of instability appears just above CV1
    (α ≈ 0.1534–0.1546 for ηM = 50), far below the onset α ≈ 0.466 of the earlier one; at
    η = 1e-4 the motion is stable there."""
    P4 = ts.TrackParams.preset("case1").with_damping("1e-4")
    P10 = ts.TrackParams.preset("case1").with_damping("1e-10")
    assert ts.stability(P4, "0.154", 50) == 0
    assert ts.stability(P10, "0.154", 50) > 0
    assert ts.stability(P10, "0.154", 50, method="branches") == ts.stability(P10, "0.154", 50)
    assert ts.stability(P10, "0.16", 50) == 0 and ts.stability(P10, "0.3", 50) == 0
    assert ts.stability(P4, "0.5", 50) > 0 and ts.stability(P10, "0.5", 50) > 0
    assert ts.stability(P4, "0.45", 50) == 0


def test_prefetched_slices_are_the_scans():
    """slices.prefetch: scans started ahead are collected by the next search instead of being made
    again, and give the same data (an executor that runs each job when it is submitted)."""
    import concurrent.futures as cf

    slices = importlib.import_module("trackstab_exact.instability.slices")

    class Eager:
        submitted = 0

        def submit(self, fn, *args):
            Eager.submitted += 1
            f = cf.Future()
            f.set_result(fn(*args))
            return f

    lo, hi, step = Fraction(46, 100), Fraction(47, 100), Fraction(1, 200)
    slices._SCANNED.clear()
    slices.prefetch(CASE4, lo, hi, step, 0.15, "serial")
    assert not slices._PENDING  # (nothing ahead in this process)
    slices.prefetch(CASE4, lo, hi, step, 0.15, Eager())
    assert Eager.submitted == 3 and len(slices._PENDING) == 3
    got = slices._scans(CASE4, [lo, lo + step, hi], 0.15, "serial", False, "test")
    assert not slices._PENDING
    slices._SCANNED.clear()
    assert got == slices._scans(CASE4, [lo, lo + step, hi], 0.15, "serial", False, "test")
    slices._SCANNED.clear()
