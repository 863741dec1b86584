"""Low damping (1e-6 … 1e-10): certified critical velocities, complete interval lists, no bridging.

The checks are independent of the continuation wherever possible: the argument principle on K
(:func:`trackstab_exact.stability`) just inside and outside every interval end, the Krawczyk
certificate of each end (its box must contain the ends found at other precisions), and the
refinement of the sampling (half the slice spacing and half the q-grid factor must give the same
branches and the same level crossings).
"""

from __future__ import annotations

import math
from fractions import Fraction

import flint
import mpmath
import pytest

import trackstab_exact as ts
from trackstab_exact import instability as inst
from trackstab_exact.instability.continuation import Tracer
from trackstab_exact.instability.level_crossing import CrossingNotCertified, certify_level_crossing

CASE1_10 = ts.TrackParams.preset("case1").with_damping("1e-10")
CASE4_6 = ts.TrackParams.preset("case4").with_damping("1e-6")

# Case 1 at damping 1e-10, ηM = 60 (Fig. 17): two intervals of instability just above CV1.  The
# first lies at the crossing of two singular frequencies (α_c ≈ 0.151650023044911) and is 1.5e-8
# wide; the second is the "sudden jump" the paper describes.  Found by this code; each end is
# checked below by the argument principle, independently of the tracing.
CASE1_WINDOWS = (("0.151650008342293", "0.151650023043903"), ("0.153120333193593", "0.154637268542106"))


def _N(P, a, eta_M):
    return int(ts.stability(P, a, eta_M))


@pytest.fixture(scope="module")
def case1_intervals():
    return ts.unstable_intervals(CASE1_10, 60, ("0.1515", "0.1555"), digits=15)


def test_case1_windows_at_1e_10_are_found_and_certified(case1_intervals):
    iv = case1_intervals
    assert iv.checked and iv.complete and not iv.unresolved
    assert [(mpmath.nstr(x.alpha_lo, 15), mpmath.nstr(x.alpha_hi, 15)) for x in iv] == list(CASE1_WINDOWS)
    for x in iv:
        assert x.N == 2
        # proven bounds, far below the digits printed
        assert 0 < x.lo_err < 1e-20 and 0 < x.hi_err < 1e-20
    assert "Krawczyk" in iv.guarantee


def test_case1_window_ends_by_the_argument_principle(case1_intervals):
    """Independent of the traced lines: N just outside every end is 0, just inside it is 2."""
    for x in case1_intervals:
        lo, hi = Fraction(mpmath.nstr(x.alpha_lo, 25)), Fraction(mpmath.nstr(x.alpha_hi, 25))
        d = Fraction(1, 10 ** 12)
        assert _N(CASE1_10, lo - d, 60) == 0 and _N(CASE1_10, lo + d, 60) == 2
        assert _N(CASE1_10, hi - d, 60) == 2 and _N(CASE1_10, hi + d, 60) == 0
        assert _N(CASE1_10, (lo + hi) / 2, 60) == 2
    # points on both sides of the ends: stable at 0.1531 and 0.1548, unstable inside
    for a, n in (("0.1531", 0), ("0.15313", 2), ("0.1535", 2), ("0.1540", 2), ("0.1546", 2), ("0.1548", 0)):
        assert _N(CASE1_10, a, 60) == n, a


def test_crossing_certificate_nests_across_precisions():
    """The Krawczyk box of one crossing at 15, 30 and 45 digits: each box holds the others'
    midpoints (a proven enclosure, not an estimate), the widths shrink with the digits, and the
    direction of the root (N grows by 2 with α) is the same."""
    lo = CASE1_WINDOWS[0][0]
    a0, q0 = float(lo), 0.0011917858318679776
    cs = {d: certify_level_crossing(CASE1_10, 60, a0, q0, digits=d) for d in (15, 30, 45)}
    for d, c in cs.items():
        assert c.dN == 2
        assert c.alpha_err < 10.0 ** -(d + 3)
        for e, o in cs.items():
            assert abs(c.alpha - o.alpha) <= c.alpha_err + o.alpha_err
    assert cs[45].alpha_err < 1e-10 * cs[15].alpha_err
    assert mpmath.nstr(cs[45].alpha, 15) == lo


def test_tangent_level_is_not_certified():
    """At a point that is not a crossing the certificate is refused, never faked."""
    with pytest.raises(CrossingNotCertified):
        certify_level_crossing(CASE4_6, 60, 0.30, 0.2, digits=15)


def test_mass_critical_velocity_case1_1e_10_carries_its_certificate():
    r = ts.mass_critical_velocity(CASE1_10, 60, ("0.1505", "0.16"), digits=15)
    assert mpmath.nstr(r.alpha, 15) == CASE1_WINDOWS[0][0]
    assert r.complete and r.unstable_components == 2
    assert 0 < r.alpha_err < 1e-20 and "Krawczyk" in r.certificate
    assert "slice scans" in r.completeness and "not a proof" in r.completeness


def test_refinement_does_not_change_the_answer_case4_1e_6():
    """Half the slice spacing and half the q-grid factor: the same branches (count, closed) and
    the same crossings of ηM = 10, 60, 600 to 10 digits (Fig. 19's crowded region)."""
    window = ("0.43", "0.455")
    base = ts.instability_lines(CASE4_6, window, 1e4, executor="serial", slice_step="0.005")
    fine = ts.instability_lines(CASE4_6, window, 1e4, executor="serial", slice_step="0.0025",
                                grid_factor=0.075)
    assert base.complete and fine.complete
    assert (base.n_branches, base.n_closed) == (fine.n_branches, fine.n_closed)
    for level in (10, 60, 600):
        a = [round(p.alpha, 10) for p in base.level_crossings(level)]
        b = [round(p.alpha, 10) for p in fine.level_crossings(level)]
        assert a == b, level
    assert [round(p.alpha, 10) for p in base.level_crossings(60)][:2] == [0.4470822778, 0.44710244]


def _stall_traces(monkeypatch, inside):
    """Make every trace stall where it first leaves the α-range where ``inside(α)`` holds."""
    real_run = Tracer.run

    def stalling_run(self, seed_alpha, seed_q, direction, slices, on_cross):
        S, end, ae = real_run(self, seed_alpha, seed_q, direction, slices, on_cross)
        out = next((i for i, x in enumerate(S) if not inside(x.alpha)), None)
        if out is not None and out > 0:
            return S[:out], "stalled", S[out - 1].alpha
        return S, end, ae

    monkeypatch.setattr(Tracer, "run", stalling_run)


WINDOW = ("0.44", "0.4525")


def test_unresolved_trace_is_reported_not_bridged(monkeypatch):
    """If the continuation cannot resolve a piece, the lines say so and the results built on
    them are not returned as complete: pieces above the onset leave the critical velocity
    complete but not the interval list; pieces below it make the critical velocity incomplete
    (strict: an error that carries the partial result)."""
    _stall_traces(monkeypatch, lambda a: a < 0.4505)
    L = ts.instability_lines(CASE4_6, WINDOW, 60, executor="serial")
    assert not L.complete and L.unresolved and all(u.reason == "stalled" for u in L.unresolved)
    r = ts.mass_critical_velocity(CASE4_6, 60, WINDOW)
    assert r.complete and mpmath.nstr(r.alpha, 15) == "0.447082277833485"
    iv = ts.unstable_intervals(CASE4_6, 60, WINDOW)
    assert not iv.complete
    with pytest.raises(inst.IncompleteResultError):
        ts.unstable_intervals(CASE4_6, 60, WINDOW, strict=True)


def test_unresolved_trace_below_the_onset_is_an_error(monkeypatch):
    _stall_traces(monkeypatch, lambda a: a > 0.4465)
    L = ts.instability_lines(CASE4_6, WINDOW, 60, executor="serial", slice_step="0.005")
    assert [u.reason for u in L.unresolved] == ["stalled"] and L.unresolved[0].alpha < 0.447
    with pytest.raises(inst.IncompleteResultError) as err:
        ts.mass_critical_velocity(CASE4_6, 60, WINDOW, slice_step="0.005")
    partial = err.value.partial
    assert partial is not None and not partial.complete
    assert mpmath.nstr(partial.alpha, 15) == "0.447082277833485"
    r = ts.mass_critical_velocity(CASE4_6, 60, WINDOW, slice_step="0.005", strict=False)
    assert not r.complete and "1 unresolved" in r.completeness


def test_argument_principle_decides_next_to_a_crossing_or_refuses():
    """Within 1e-11 … 1e-14 of a crossing at damping 1e-10 the root q_M lies within one ulp of
    the real q-axis; the argument principle then re-evaluates K in ball arithmetic and still
    decides (stable below, unstable above the crossing), or refuses — never guesses."""
    lo = Fraction(mpmath.nstr(certify_level_crossing(CASE1_10, 60, 0.1531203331935928, 0.003555831030490806,
                                                     digits=25).alpha, 25))
    for k in (11, 12, 14):
        d = Fraction(1, 10 ** k)
        assert _N(CASE1_10, lo - d, 60) == 0 and _N(CASE1_10, lo + d, 60) == 2
    with pytest.raises(inst.OnStabilityBoundary):
        ts.stability(CASE1_10, lo, 60)


@pytest.mark.parametrize("call", [
    lambda: ts.stability(CASE4_6.with_damping("1e-13"), "0.3", 60),
    lambda: ts.instability_lines(CASE4_6.with_damping("1e-14"), ("0.3", "0.4"), 1e4),
    lambda: ts.mass_critical_velocity(CASE4_6.with_damping("2"), 60),
    lambda: ts.stability(CASE4_6, 100, 60),
    lambda: ts.mass_critical_velocity(CASE4_6, 60, ("0.05", "50")),
    lambda: ts.d_decomposition(CASE4_6, 100, 60),
])
def test_outside_the_supported_range_refuses_at_once(call):
    """Bounded time: damping outside [1e-12, 1] and α beyond the supported range are refused with
    a one-line error naming the parameter (d_decomposition at α = 100 included, which would otherwise run unbounded)."""
    with pytest.raises(ValueError) as err:
        call()
    msg = str(err.value)
    assert "\n" not in msg and any(w in msg for w in ("eta_p", "alpha", "alpha_range"))


def test_lowest_supported_damping_answers():
    """Damping 1e-12 (the bottom of the supported range): a stability verdict in bounded time."""
    P = CASE4_6.with_damping("1e-12")
    assert _N(P, "0.30", 60) == 0
    assert _N(P, "0.46", 60) == int(ts.stability(P, "0.46", 60, method="branches")) == 4


def test_flexibility_box_is_what_krawczyk_needs():
    """The Jacobian over a box comes from ball values valid on the whole box (see
    test_flexibility for the enclosure property); a box that straddles a pole collision is
    refused (None), so a certificate is never built on it."""
    box = ts.flexibility_box(CASE4_6, flint.arb("0.4470822778334851", 1e-20),
                             flint.acb(flint.arb("0.006768714625598442", 1e-20)), prec=128)
    assert box is not None
    assert all(x.rad() < 1e-3 * abs(x.mid()) for x in box)  # wide enough for the test, still tight


CASE4_10 = ts.TrackParams.preset("case4").with_damping("1e-10")


@pytest.mark.parametrize("alpha, q", [(0.43929965420458345, 0.0015621900935050962),
                                      (0.46077737571216487, 0.003706297889808571)])
def test_krawczyk_certifies_crossings_where_q_is_small(alpha, q):
    """Case 4 at 1e-10, ηM = 60: crossings with q ≈ 0.002 ≪ α ≈ 0.45.  A Krawczyk box
    starting at 10^-(digits+6) relative has a q-side too thin for the α-error the Jacobian leaks
    into it: it is never certified (unstable_intervals would say checked=False and miss the N = 4
    interval above the second).  Both are certified, the direction equal to the jump of N by the
    argument principle."""
    c = certify_level_crossing(CASE4_10, 60, alpha, q, digits=12)
    assert 0 < c.alpha_err < 1e-25 and abs(float(c.alpha) - alpha) < 1e-12
    d = Fraction(1, 10 ** 9)
    a = Fraction(float(c.alpha))
    assert _N(CASE4_10, a + d, 60) - _N(CASE4_10, a - d, 60) == c.dN


def _fraction(x):
    return x if isinstance(x, Fraction) else Fraction(float(x))


@pytest.mark.slow
@pytest.mark.parametrize("case", ["case1", "case3", "case4"])
def test_unstable_intervals_checked_at_1e_10(case):
    """Every α-interval of instability at ηM = 10, 60, 600 in the windows of Figs. 17–19 at
    damping 1e-10: every end certified and every count confirmed (checked), no unresolved trace
    (complete); inside each interval the argument principle gives its N."""
    P = ts.TrackParams.preset(case).with_damping("1e-10")
    window = _WINDOWS[case][0]
    for level in (10, 60, 600):
        ivs = ts.unstable_intervals(P, level, window, digits=12, executor="serial", progress=False)
        assert ivs.checked and ivs.complete, (case, level)
        for iv in ivs:
            mid = (_fraction(iv.alpha_lo) + _fraction(iv.alpha_hi)) / 2
            assert _N(P, mid, level) == iv.N, (case, level, float(mid))


# ----------------------------------------------------------------------------- slow: Figs. 17–19
_WINDOWS = {"case1": (("0.14", "0.63"), 1e5), "case3": (("0.25", "0.8"), 1e4), "case4": (("0.25", "0.8"), 1e4)}


@pytest.mark.slow
@pytest.mark.parametrize("case", ["case1", "case3", "case4"])
@pytest.mark.parametrize("eta", ["1e-4", "1e-6", "1e-10"])
def test_refinement_convergence_in_the_figure_windows(case, eta):
    """In the windows of Figs. 17–19, halving the slice spacing and the q-grid
    factor, and taking the square root of the ladder ratio (twice the rungs), changes neither the branch count, the closed-branch count nor the crossings of
    ηM = 10, 60, 600 (10 digits); both runs are complete (no unresolved piece); the argument
    principle sees N change across every crossing.  (Two crossings a coarser trace misses are
    held this way: Case 4 at 1e-10, ηM = 10, α = 0.4456058659, where a chord search returned
    an unconverged point; Case 3 at 1e-10, α ≈ 0.63946 and 0.64440, where a branch ended at a
    zero of Re K from a last sample below the level.)"""
    P = ts.TrackParams.preset(case).with_damping(eta)
    window, emax = _WINDOWS[case]
    base = ts.instability_lines(P, window, emax, executor="serial", slice_step="0.005")
    fine = ts.instability_lines(P, window, emax, executor="serial", slice_step="0.0025", grid_factor=0.075,
                                ladder_ratio=math.sqrt(inst.LADDER_RATIO))
    assert base.complete, (base.unresolved, base.unmatched_at)
    assert fine.complete, (fine.unresolved, fine.unmatched_at)
    assert (base.n_branches, base.n_closed) == (fine.n_branches, fine.n_closed)
    for level in (10, 60, 600):
        crossings = base.level_crossings(level)
        a = [round(p.alpha, 10) for p in crossings]
        b = [round(p.alpha, 10) for p in fine.level_crossings(level)]
        assert a == b, (level, a, b)
        # independent of both traces: N changes across every crossing (argument principle)
        al = [Fraction(p.alpha) for p in crossings]
        for k, c in enumerate(al):
            gap = min([abs(c - o) for j, o in enumerate(al) if j != k] + [Fraction(1, 10 ** 8)])
            d = max(gap / 3, Fraction(1, 10 ** 11))
            assert _N(P, c - d, level) != _N(P, c + d, level), (level, float(c))


def test_asymptote_through_an_undecidable_K_is_left_unclassified():
    """Found by the atlas (Case 3 with κp = 0.3, κb = 2.0309176209, damping 1e-4): classifying
    where a branch leaves the window took a Newton step to a point where K's poles cannot be
    separated within the precision cap; such an asymptote is left
    unclassified (nothing raises out of mass_critical_velocity) and the answer is certified as usual."""
    P = ts.TrackParams.preset("case3").with_(kappa_p="0.3", kappa_b="2.0309176209").with_damping("1e-4")
    r = ts.mass_critical_velocity(P, 60)
    assert r.complete and mpmath.nstr(r.alpha, 15) == "0.794549501319623" and r.alpha_err < 1e-20
    a = Fraction(mpmath.nstr(r.alpha, 25))
    assert _N(P, a - Fraction(1, 10 ** 10), 60) == 0 and _N(P, a + Fraction(1, 10 ** 10), 60) == 2


@pytest.mark.parametrize("case, eta, window", [
    ("case4", "1e-6", ("0.42", "0.45")),
    ("case3", "1e-6", ("0.43", "0.46")),
])
def test_every_resonance_in_the_window_gets_slices_down_to_its_core(case, eta, window):
    """At a CV or FCV a branch point goes through q = 0 (K's structure there is ~η wide in α):
    the lines must put complete slices next to its core.  The resonances come from the exact
    route (:func:`critical_velocities`), the slices from the lines' own core prediction.  (A
    branch-point Newton asking for 1e-12 relative accuracy of q next to q = 0 fails at random
    there; the core of Case 4's CV2 0.43695 must get its ladder.)"""
    P = ts.TrackParams.preset(case).with_damping(eta)
    L = ts.instability_lines(P, window, 60, executor="serial", slice_step="0.01")
    lo, hi = (float(x) for x in window)
    res = [float(r.alpha) for r in ts.critical_velocities(P.undamped_copy()) if lo < float(r.alpha) < hi]
    assert res  # the window holds at least one resonance
    slices = [float(a) for a in L.slices]
    eta_f = float(eta)
    for a in res:
        # the ladder's innermost pair sits at the core width (a few η) from the crossing
        assert min(abs(s - a) for s in slices) < 20 * eta_f, (a, sorted(slices))


def test_a_branch_through_a_zero_of_re_k_crosses_every_level_on_its_way():
    """Case 3 at 1e-10 next to α ≈ 0.6394 and 0.6444: two branches end where Re K → 0 (ηM → +∞).
    The trace approaches that zero with shorter steps until ηM is above the window's cap, so the
    crossings of every level are bracketed by samples (the old trace stopped at the first sample
    past the zero, from ηM ≈ 9: level_crossings(10) missed both).  The argument principle
    confirms that N changes across each."""
    P = ts.TrackParams.preset("case3").with_damping("1e-10")
    L = ts.instability_lines(P, ("0.638", "0.646"), 100, executor="serial", slice_step="0.005")
    assert L.complete
    assert "K->0" not in {e for b in L for e in b.ends}  # left through the top of the window
    cr = [round(c.alpha, 10) for c in L.level_crossings(10)]
    assert cr == [0.6394606897, 0.64440277]
    for c in cr:
        c = Fraction(str(c))
        d = Fraction(1, 10 ** 9)
        assert _N(P, c - d, 10) != _N(P, c + d, 10)


@pytest.mark.slow
def test_readme_low_damping_numbers_are_what_the_code_prints():
    """The README's low-damping block quotes α_cr and alpha_err: they are what the call returns."""
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    m = re.search(r"mass_critical_velocity\(P1, 60, digits=15\)\s+# ([0-9.]+), alpha_err ≈ ([0-9.e+-]+)", text)
    assert m, "the README's low-damping block changed shape"
    r = ts.mass_critical_velocity(CASE1_10, 60, digits=15)
    assert mpmath.nstr(r.alpha, 15) == m.group(1)
    assert 0.5 < r.alpha_err / float(m.group(2)) < 2
