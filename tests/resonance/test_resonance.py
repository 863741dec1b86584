"""Tests of trackstab_exact.resonance: exact critical velocities (Sec. 3.3) vs the modal route (Sec. 3.4)."""

from __future__ import annotations

import csv
import io
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from hypothesis import assume, given, settings
from reference_values import TABLE3_LABELS, TABLE3_RESONANCES, TRACK_RESONANCE
from strategies import track_params

import trackstab_exact as ts
from trackstab_exact import TrackParams
from trackstab_exact import resonance as rs

PRESETS = ["track", "case1", "case2", "case3", "case4"]


@pytest.fixture(scope="module")
def exact30():
    return {n: ts.critical_velocities(TrackParams.preset(n), 30) for n in PRESETS}


@pytest.fixture(scope="module")
def modal30():
    return {n: ts.modal_critical_velocities(TrackParams.preset(n), 30) for n in PRESETS}


def _ulp(x: mpmath.mpf, digits: int) -> mpmath.mpf:
    """One unit in the ``digits``-th significant decimal place of x."""
    return mpmath.mpf(10) ** (int(mpmath.floor(mpmath.log10(abs(x)))) - digits + 1)


# ------------------------------------------------------------------ paper values
@pytest.mark.parametrize("case", sorted(TABLE3_RESONANCES))
def test_table3(case, exact30):
    table = exact30[case]
    ref = TABLE3_RESONANCES[case]
    assert len(table) == len(ref)
    for r, (alpha_ref, kind_ref) in zip(table, ref):
        assert r.kind == kind_ref
        assert round(float(r.alpha), 3) == pytest.approx(alpha_ref, abs=1e-12)
    assert [r.label for r in table] == TABLE3_LABELS[case]


def test_track_single_resonance(exact30):
    table = exact30["track"]
    assert len(table) == 1
    (r,) = table
    d = TRACK_RESONANCE["decimals"]
    assert round(float(r.p), d) == pytest.approx(TRACK_RESONANCE["p"], abs=1e-12)
    assert round(float(r.alpha), d) == pytest.approx(TRACK_RESONANCE["alpha"], abs=1e-12)
    assert r.kind == "CV"


# ------------------------------------------------------------ two routes agree
@pytest.mark.parametrize("name", PRESETS)
def test_exact_and_modal_agree_on_presets(name, exact30, modal30):
    agree = ts.resonance_agreement(exact30[name], modal30[name])
    assert agree["count_agree"] and agree["labels_agree"]
    assert agree["digits"] >= 25


@settings(max_examples=30, deadline=None)
@given(track_params(damping=None, eta_N=(-0.3, 0.3)))
def test_exact_and_modal_agree_hypothesis(P):
    if not ts.static_stability_limit_ok(P):
        with pytest.raises(ValueError, match="buckling"):
            ts.critical_velocities(P, 30)
        assume(False)
    exact = ts.critical_velocities(P, 30)
    modal = ts.modal_critical_velocities(P, 30)
    assert len(exact) in (1, 3, 5)
    assert list(exact.kinds) == ["CV" if i % 2 == 0 else "FCV" for i in range(len(exact))]
    agree = ts.resonance_agreement(exact, modal)
    assert agree["labels_agree"], (str(exact), str(modal))
    assert agree["digits"] >= 25


# ------------------------------------------------------- precision and certificates
@pytest.mark.parametrize("name", ["track", "case1", "case4"])
def test_convergence_in_precision(name):
    P = TrackParams.preset(name)
    ref = ts.critical_velocities(P, 100)
    assert all(mpmath.mpf(10) ** -100 * 5 * abs(r.alpha) >= r.alpha_err for r in ref)
    for d in (15, 30, 100):
        t = ts.critical_velocities(P, d) if d != 100 else ref
        assert len(t) == len(ref)
        with mpmath.workdps(120):
            for a, b in zip(t, ref):
                assert (a.kind, a.branch) == (b.kind, b.branch)
                for x, y, ex, ey in ((a.alpha, b.alpha, a.alpha_err, b.alpha_err), (a.p, b.p, a.p_err, b.p_err)):
                    # correctly rounded: within half a unit of the d-th digit, and the certified
                    # error bounds are consistent with the 100-digit value
                    assert abs(x - y) <= _ulp(y, d) / 2 * (1 + mpmath.mpf(10) ** -10)
                    assert ex <= _ulp(y, d) / 2 * (1 + mpmath.mpf(10) ** -10)
                    assert abs(x - y) <= ex + ey
    # the first 30 digits of the 100-digit values are the 30-digit values
    t30 = ts.critical_velocities(P, 30)
    for a, b in zip(t30, ref):
        with mpmath.workdps(120):
            assert abs(a.alpha - b.alpha) <= _ulp(b.alpha, 30) / 2 * (1 + mpmath.mpf(10) ** -10)
            assert abs(a.p - b.p) <= _ulp(b.p, 30) / 2 * (1 + mpmath.mpf(10) ** -10)


def test_digits_100_vs_modal_100():
    P = TrackParams.preset("case3")
    agree = ts.resonance_agreement(ts.critical_velocities(P, 100), ts.modal_critical_velocities(P, 100))
    assert agree["labels_agree"] and agree["digits"] >= 95


@pytest.mark.parametrize("digits", [4400, 5000])
def test_digits_beyond_python_int_str_limit(digits):
    """Digits 4300 … 5000 are accepted and work: the decimal rounding does not go through str()
    of big ints (Python's 4300-digit limit raised "Exceeds the limit" there).  The result is
    checked against a 4250-digit run: the two certified balls must overlap."""
    P = TrackParams.preset("case4")
    lo, hi = ts.critical_velocities(P, 4250), ts.critical_velocities(P, digits)
    assert len(lo) == len(hi) >= 1
    with mpmath.workprec(20000):
        for a, b in zip(lo.resonances, hi.resonances):
            assert 0 < b.alpha_err < mpmath.mpf(10) ** -(digits - 1) * b.alpha
            assert abs(a.alpha - b.alpha) <= a.alpha_err + b.alpha_err
            assert abs(a.p - b.p) <= a.p_err + b.p_err


def test_fallback_number_field_gcd_agrees():
    for name in ("track", "case1", "case4"):
        P = TrackParams.preset(name)
        a = ts.critical_velocities(P, 30, _force_field_gcd=True)
        b = ts.critical_velocities(P, 30)
        assert [(r.alpha, r.p, r.kind, r.branch) for r in a] == [(r.alpha, r.p, r.kind, r.branch) for r in b]


# ------------------------------------------------------------------ close pairs
def _bisect_merge(base: TrackParams, lo: Fraction, hi: Fraction, steps: int) -> TrackParams:
    """κb between lo (3 resonances) and hi (5) where CV1 and FCV are about to merge."""
    n_lo = len(ts.critical_velocities(base.with_(kappa_b=lo), 10))
    n_hi = len(ts.critical_velocities(base.with_(kappa_b=hi), 10))
    assert (n_lo, n_hi) == (3, 5)
    for _ in range(steps):
        mid = (lo + hi) / 2
        if len(ts.critical_velocities(base.with_(kappa_b=mid), 10)) == 5:
            hi = mid
        else:
            lo = mid
    return base.with_(kappa_b=hi)


def test_close_pair_resolved_and_confirmed_by_modal_route():
    P = _bisect_merge(TrackParams.preset("case1"), Fraction(5), Fraction(7), 36)
    exact = ts.critical_velocities(P, 30)
    assert [r.label for r in exact] == ["CV1", "FCV", "CV2", "FCV", "CV3"]
    gap = (exact[1].alpha - exact[0].alpha) / exact[0].alpha
    assert 0 < gap < mpmath.mpf(10) ** -12          # an FCV/CV pair equal to 12 digits
    modal = ts.modal_critical_velocities(P, 30)
    agree = ts.resonance_agreement(exact, modal)
    assert agree["labels_agree"] and agree["digits"] >= 25


def test_very_close_pair_needs_more_precision():
    # CV1/FCV equal to ~66 digits: the 30-digit values coincide, but the working precision is
    # raised until the enclosures are disjoint, so the ordering and the kinds are certified.
    P = _bisect_merge(TrackParams.preset("case1"), Fraction(5), Fraction(7), 140)
    exact = ts.critical_velocities(P, 30)
    assert [r.kind for r in exact] == ["CV", "FCV", "CV", "FCV", "CV"]
    assert exact[0].alpha == exact[1].alpha           # equal to 30 digits …
    assert exact.prec > int(30 * 3.33) + 64           # … separated at a higher precision
    assert exact[0].p < exact[1].p
    hi = ts.critical_velocities(P, 100)
    with mpmath.workdps(120):
        gap = (hi[1].alpha - hi[0].alpha) / hi[0].alpha
    assert mpmath.mpf(10) ** -80 < gap < mpmath.mpf(10) ** -50


# -------------------------------------------------------------- modal picture
@pytest.mark.parametrize("name", PRESETS)
def test_labels_match_dispersion_branches(name, exact30):
    P = TrackParams.preset(name)
    for r in exact30[name]:
        p = float(r.p)
        w = ts.dispersion_branches(P, np.array([p]))[0]
        k = int(np.argmin(np.abs(w - float(r.alpha) * p)))
        assert k + 1 == r.branch
        assert abs(w[k] - float(r.alpha) * p) < 1e-9 * w[k]
        h = 1e-4 * p
        a = ts.alpha_branches(P, np.array([p - h, p, p + h]))[:, k]
        if r.kind == "CV":
            assert a[0] > a[1] and a[2] > a[1]
        else:
            assert a[0] < a[1] and a[2] < a[1]


def test_damping_is_ignored():
    P = TrackParams.preset("case3")
    a = ts.critical_velocities(P, 20)
    b = ts.critical_velocities(P.with_damping("0.1"), 20)
    assert [(r.alpha, r.p) for r in a] == [(r.alpha, r.p) for r in b]
    assert "damping ignored" in str(a)


def test_eta_s_and_eta_N_nonzero():
    # ηs > 0: the leading-coefficient line μb ᾱ = ηs is a root of the resultant but no resonance
    P = TrackParams.preset("track").with_(eta_N="-0.2")
    t = ts.critical_velocities(P, 30)
    asym = mpmath.sqrt(mpmath.mpf(7) / 160)
    assert all(abs(r.alpha - asym) > 1e-3 for r in t)
    S = rs.resonance_system(P)
    assert any("leading coefficient" in f.role for f in S.factors)
    agree = ts.resonance_agreement(t, ts.modal_critical_velocities(P, 30))
    assert agree["labels_agree"] and agree["digits"] >= 25


def test_buckled_params_raise():
    P = TrackParams.preset("case4").with_(eta_N="0.3")
    assert not ts.static_stability_limit_ok(P)
    with pytest.raises(ValueError, match="buckling"):
        ts.critical_velocities(P)
    with pytest.raises(ValueError, match="buckling"):
        ts.modal_critical_velocities(P)
    assert ts.static_stability_limit_ok(P.with_(eta_N="0.14"))


# ------------------------------------------------------------- errors and tables
@pytest.mark.parametrize("digits", [0, -3, 2.5, True, "30", 10**6])
def test_bad_digits(digits):
    with pytest.raises(ValueError, match="digits"):
        ts.critical_velocities(TrackParams.preset("case2"), digits)


def test_bad_params():
    with pytest.raises(ValueError, match="params"):
        ts.critical_velocities({"mu_s": 1})


def test_structure_check_raises_with_details():
    P = TrackParams.preset("case1")
    one = rs.Resonance(mpmath.mpf(1), mpmath.mpf(1), "CV", 3)
    with pytest.raises(ts.ResonanceCountError) as e:
        rs.check_resonance_structure([one, one], P, "exact")
    assert len(e.value.details["pairs"]) == 2
    with pytest.raises(ts.ResonanceCountError, match="alternate"):
        rs.check_resonance_structure([one, one, one], P, "exact")
    cv1 = rs.Resonance(mpmath.mpf(1), mpmath.mpf(1), "CV", 1)
    with pytest.raises(ts.ResonanceCountError, match="branch 1"):
        rs.check_resonance_structure([cv1], P, "exact")


def test_table_output(exact30, tmp_path):
    t = exact30["case1"]
    s = str(t)
    assert "CV1" in s and "FCV" in s and "CV3" in s
    recs = t.table_rows()
    assert [r["label"] for r in recs] == TABLE3_LABELS["case1"]
    assert all(len(r["alpha"].replace(".", "").lstrip("0")) >= 30 for r in recs)
    path = tmp_path / "res.csv"
    text = t.to_csv(path)
    rows = list(csv.DictReader(io.StringIO(path.read_text())))
    with open(path, newline="") as fh:
        assert text == fh.read()
    assert len(rows) == 5
    assert rows[4]["alpha"] == recs[4]["alpha"]
    with mpmath.workdps(50):
        assert abs(mpmath.mpf(rows[4]["alpha"]) - t[4].alpha) <= _ulp(t[4].alpha, 30) / 1000
    assert len(t) == 5 and t[0] is t.resonances[0] and list(t) == list(t.resonances)
    assert t[0].frequency == t[0].alpha * t[0].p


def test_table_with_scaling():
    sc = TrackParams.from_physical(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="48e6", k_b="108e6", k_f="60e6")
    t = ts.critical_velocities(sc.params, 15).with_scaling(sc)
    r = t.to_records()[0]
    v = float(t[0].alpha) * float(sc.v_ref)
    assert float(r["speed_mps"]) == pytest.approx(v, rel=1e-10)
    assert float(r["speed_kmh"]) == pytest.approx(3.6 * v, rel=1e-10)


def test_to_frame(exact30):
    pd = pytest.importorskip("pandas")
    df = exact30["case3"].to_frame()
    assert isinstance(df, pd.DataFrame) and list(df["kind"]) == ["CV", "FCV", "CV"]


def test_dispersion_branches_values():
    P = TrackParams.preset("case2")
    p = np.array([0.0, 0.5, 3.0])
    w = ts.dispersion_branches(P, p)
    assert w.shape == (3, 3)
    assert np.all(np.diff(w, axis=1) > 0)
    # ϖ² are the roots of the generated cubic (Eq. 68)
    for i, pp in enumerate(p):
        e = [float(c) for c in ts.polynomials.modal_cubic(pp, *P.as_tuple(float))]
        for k in range(3):
            lam = w[i, k] ** 2
            val = ((e[3] * lam + e[2]) * lam + e[1]) * lam + e[0]
            assert abs(val) < 1e-9 * max(abs(c) for c in e) * max(1, lam) ** 3
    a = ts.alpha_branches(P, np.array([2.0]))[0]
    assert np.allclose(a, ts.dispersion_branches(P, np.array([2.0]))[0] / 2, rtol=1e-14)


def test_complex_double_roots_hold_the_resonances():
    # the public seam steady.py needs: every root ᾱ of the resultant with its double root p̄;
    # the real ones with ᾱ, p̄ > 0 are exactly the resonances of the exact route
    P = TrackParams.preset("case1")
    table = ts.critical_velocities(P, 20)
    roots = rs.complex_double_roots(P, 160)
    real = sorted((float(r.alpha_sq.real.mid()), float(r.p_sq.real.mid())) for r in roots
                  if r.alpha_sq.imag.is_zero() and r.alpha_sq.real > 0 and r.p_sq.real > 0)
    assert len(real) == len(table)
    for (a2, p2), res in zip(real, table):
        assert abs(a2 - float(res.alpha) ** 2) < 1e-12 * a2
        assert abs(p2 - float(res.p) ** 2) < 1e-12 * p2
