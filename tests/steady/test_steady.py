"""Tests of trackstab_exact.steady: steady deflection, parametric sweep, pseudocritical velocities."""

from __future__ import annotations

from fractions import Fraction

import flint
import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_values import TABLE3_PCV, TABLE3_RESONANCES
from strategies import track_params
from trackstab_exact import TrackParams
from trackstab_exact import polynomials as gen
from trackstab_exact.steady import (
    parametric_sweep,
    pseudocritical_candidates,
    pseudocritical_velocities,
    steady_deflection,
    steady_shape,
    winkler_steady_deflection,
)


# ------------------------------------------------------------------ helpers
def _quadrature(params, alpha, xi, layer="beam", dps=16):
    """(1/2π) ∫ 8 num/d3st e^{ipξ} dp on the real axis (mpmath), no residues."""
    name = {"beam": "d2st", "sleeper": "nVst", "ballast": "nUst"}[layer]
    with mpmath.workdps(dps):
        P = params.as_tuple(lambda f: mpmath.mpf(f.numerator) / f.denominator)
        a = mpmath.mpf(alpha.numerator) / alpha.denominator
        I = mpmath.mpc(0, 1)
        num = getattr(gen, name)(a, *P, I=I)
        den = gen.d3st(a, *P, I=I)

        def f(p):
            n = sum(c * p ** k for k, c in enumerate(num))
            d = sum(c * p ** k for k, c in enumerate(den))
            return (8 * n / d * mpmath.exp(I * p * xi)).real

        # split at the real parts of the poles (peaks of the integrand)
        roots = np.roots([complex(c) for c in den[::-1]])
        cuts = sorted({0.0, *[float(r.real) for r in roots if abs(r.real) < 60]})
        pts = [-mpmath.inf] + [mpmath.mpf(c) for c in cuts] + [mpmath.inf]
        return float(mpmath.quad(f, pts, maxdegree=10) / (2 * mpmath.pi))


def _local_extremes_grid(al, y):
    return [float(al[i]) for i in range(1, len(y) - 1) if (y[i] - y[i - 1]) * (y[i + 1] - y[i]) < 0]


CASE2 = TrackParams.preset("case2")
CASE3 = TrackParams.preset("case3")
CASE4 = TrackParams.preset("case4")


# ------------------------------------------------------------ steady deflection
@pytest.mark.parametrize("layer,eta,alpha", [
    ("beam", "0.1", "0.3"), pytest.param("beam", "0.05", "0.62", marks=pytest.mark.slow),
    ("sleeper", "0.05", "0.62"), ("ballast", "0.02", "1.1")])
def test_direct_quadrature(layer, eta, alpha):
    P = TrackParams.preset("case1").with_damping(eta)
    xi = [-1.5, 0.7]
    got = steady_deflection(P, float(alpha), xi, layer=layer)
    for x, g in zip(xi, got):
        ref = _quadrature(P, Fraction(alpha), x, layer)
        assert g == pytest.approx(ref, rel=1e-7, abs=1e-9)


@pytest.mark.slow
def test_direct_quadrature_track_with_shear():
    P = TrackParams.preset("track").with_damping("0.05")
    for x in (-2.0, 1.0):
        assert steady_deflection(P, 0.5, x) == pytest.approx(_quadrature(P, Fraction(1, 2), x), rel=1e-7)


@pytest.mark.parametrize("digits", [15, 30, 100])
def test_precision_convergence(digits):
    """Balls at 15, 30, 100 digits nest, have the claimed width and agree with float mode."""
    P = CASE3.with_damping("0.01")
    v = steady_deflection(P, "0.42", "-0.75", digits=digits)
    assert isinstance(v, flint.arb)
    assert v.rad() <= abs(v.mid()) * 10.0 ** (-digits + 1)
    hi = steady_deflection(P, "0.42", "-0.75", digits=digits + 20)
    assert v.overlaps(hi)
    assert float(v.mid()) == pytest.approx(steady_deflection(P, 0.42, -0.75), rel=1e-10)


def test_precision_undamped_radiation_matches_float():
    v = steady_deflection(CASE2, "0.59", ["-3", "0", "2"], digits=30)
    f = steady_deflection(CASE2, 0.59, [-3, 0, 2])
    for a, b in zip(v, f):
        assert float(a.mid()) == pytest.approx(b, rel=1e-10, abs=1e-12)


def test_radiation_limit_is_vanishing_damping():
    """Undamped (radiation rule) = limit of vanishing positive damping, linear in η."""
    xi = np.array([-5.0, -1.0, 0.0, 1.0, 5.0])
    w0 = steady_deflection(CASE2, 0.3, xi)
    d1 = np.abs(steady_deflection(CASE2.with_damping("1e-6"), 0.3, xi) - w0).max()
    d2 = np.abs(steady_deflection(CASE2.with_damping("1e-7"), 0.3, xi) - w0).max()
    assert d1 < 1e-4
    assert d2 < 0.2 * d1


def test_continuity_at_the_load():
    P = CASE4.with_damping("0.001")
    w = steady_deflection(P, 0.31, [-1e-9, 0.0, 1e-9])
    assert np.ptp(w) < 1e-7 * abs(w[1])


@settings(max_examples=15)
@given(track_params(damping=None, eta_N=(0, 0), eta_s=(0, 0)))
def test_static_limit_kappa_eff(P):
    """α = 0, undamped, ηs = 0: w̃(0) = κ_eff^(−3/4) (springs in series under a Winkler beam)."""
    k = float(P.kappa_eff)
    assert steady_deflection(P, 0, 0) == pytest.approx(k ** -0.75, rel=1e-9)
    # and α → 0 is continuous
    assert steady_deflection(P, 1e-4, 0) == pytest.approx(k ** -0.75, rel=1e-4)


def test_static_layers_are_springs_in_series():
    """α = 0, ηs = 0: ũ_s = r1 w̃, ũ_b = r2 ũ_s with the static spring ratios."""
    P = TrackParams.preset("case3")
    kp, kb = float(P.kappa_p), float(P.kappa_b)
    r2 = kb / (kb + 1)
    r1 = kp / (kp + kb - kb * r2)
    xi = np.array([-2.0, 0.0, 1.3])
    w = steady_deflection(P, 0, xi)
    us = steady_deflection(P, 0, xi, layer="sleeper")
    ub = steady_deflection(P, 0, xi, layer="ballast")
    assert us == pytest.approx(r1 * w, rel=1e-9, abs=1e-12)
    assert ub == pytest.approx(r2 * us, rel=1e-9, abs=1e-12)


def test_cofactors_solve_the_system():
    """W, V, U = 8 (d2st, nVst, nUst)/d3st solve the steady 3×3 system at a sample p (Eq. 58)."""
    P = TrackParams.preset("track")
    Pt = P.as_tuple(float)
    a, p = 0.7, 1.3 + 0.2j
    ev = lambda cs: sum(complex(c) * p ** k for k, c in enumerate(cs))  # noqa: E731
    d3 = ev(gen.d3st(a, *Pt, I=1j))
    W, V, U = (8 * ev(getattr(gen, n)(a, *Pt, I=1j)) / d3 for n in ("d2st", "nVst", "nUst"))
    mu_s, mu_b, kp, kb, es, eN, ep, eb, ef = Pt
    D1 = p ** 4 - 4 * p ** 2 * a ** 2 - 4 * p ** 2 * eN
    D2 = kp - 2j * p * a * ep
    D3 = -mu_s * p ** 2 * a ** 2
    D4 = kb - 2j * p * a * eb
    D5 = -mu_b * p ** 2 * a ** 2 + es * p ** 2
    D6 = 1 - 2j * p * a * ef
    A = np.array([[D1 + 4 * D2, -4 * D2, 0], [-D2, D2 + D3 + D4, -D4], [0, -D4, D4 + D5 + D6]])
    assert A @ np.array([W, V, U]) == pytest.approx(np.array([8, 0, 0]), abs=1e-10)


@pytest.mark.parametrize("alpha", [0.3, 0.8, 1.5])
def test_winkler_reference_beam(alpha):
    """κp, κb → ∞, μs, μb → 0, ηs = 0: the classical Winkler closed form, error ∝ 1/κ."""
    xi = np.array([-3.0, -1.0, 0.0, 0.5, 2.0])
    w = winkler_steady_deflection(alpha, xi)
    errs = []
    for K in (1e3, 1e4, 1e5):
        P = TrackParams(mu_s=1 / K, mu_b=1 / K, kappa_p=K, kappa_b=K, eta_s=0)
        errs.append(np.abs(steady_deflection(P, alpha, xi) - w).max())
    assert errs[2] < 1e-4
    assert errs[1] / errs[0] == pytest.approx(0.1, rel=0.2)
    assert errs[2] / errs[1] == pytest.approx(0.1, rel=0.2)


def test_winkler_closed_form_values():
    assert winkler_steady_deflection(0, 0) == pytest.approx(1.0)
    assert winkler_steady_deflection(0.6, 0) == pytest.approx(1 / np.sqrt(1 - 0.36))
    assert winkler_steady_deflection(2.0, 0) == 0.0
    with pytest.raises(ValueError, match="alpha"):
        winkler_steady_deflection(1, 0)


def test_bad_arguments():
    with pytest.raises(ValueError, match="alpha"):
        steady_deflection(CASE2, -0.1, 0)
    with pytest.raises(ValueError, match="alpha"):
        steady_deflection(CASE2, float("nan"), 0)
    with pytest.raises(ValueError, match="xi"):
        steady_deflection(CASE2, 0.3, [0.0, float("inf")])
    with pytest.raises(ValueError, match="layer"):
        steady_deflection(CASE2, 0.3, 0, layer="rail")
    with pytest.raises(ValueError, match="digits"):
        steady_deflection(CASE2, 0.3, 0, digits=0)
    with pytest.raises(ValueError, match="params"):
        steady_deflection("case2", 0.3, 0)
    with pytest.raises(ValueError, match="alphas"):
        parametric_sweep(CASE2, [0.1, -0.2], progress=False)


def test_accepts_number_types():
    ref = steady_deflection(CASE2, 0.25, 0.5)
    for a in ("0.25", Fraction(1, 4), mpmath.mpf("0.25"), flint.arb("0.25")):
        assert steady_deflection(CASE2, a, "0.5") == pytest.approx(ref, rel=1e-12)


def test_steady_shape():
    S = steady_shape(CASE3.with_damping("0.01"), 0.3, np.linspace(-5, 5, 11))
    assert S.w[5] == pytest.approx(steady_deflection(CASE3.with_damping("0.01"), 0.3, 0.0))
    assert len(S.to_records()) == 11


# ---------------------------------------------------------------- parametric sweep
def test_sweep_extremes_bound_a_dense_grid_damped():
    """Damped: the sweep's global max/min dominate a dense ξ-grid and are attained at ξ_max/ξ_min."""
    P = CASE2.with_damping("0.05")
    al = np.array([0.149, 0.3, 0.599])
    S = parametric_sweep(P, al, progress=False)
    xi = np.linspace(-40, 40, 2001)
    for i, a in enumerate(al):
        w = steady_deflection(P, a, xi)
        assert S.w_max[i] >= w.max() - 1e-12
        assert S.w_min[i] <= w.min() + 1e-12
        assert S.w_max[i] - w.max() < 2e-3 * abs(S.w_max[i])
        assert steady_deflection(P, a, S.xi_max[i]) == pytest.approx(S.w_max[i], rel=1e-9)
        assert S.w_active[i] == pytest.approx(steady_deflection(P, a, 0.0), rel=1e-12)


def test_sweep_undamped_radiated_wave_supremum():
    """Undamped: far behind the load the radiated wave keeps its amplitude (PCV2 of Case 2:
    the supremum is that amplitude, approached at ξ → −∞); at PCV1 the near field is higher."""
    S = parametric_sweep(CASE2, [0.149, 0.599], progress=False)
    assert S.xi_max[1] == -np.inf and S.xi_min[1] == -np.inf
    assert S.w_max[1] == pytest.approx(-S.w_min[1], rel=1e-12)
    assert np.isfinite(S.xi_max[0])
    assert steady_deflection(CASE2, 0.149, S.xi_max[0]) == pytest.approx(S.w_max[0], rel=1e-9)
    for i, a in enumerate((0.149, 0.599)):
        w = steady_deflection(CASE2, a, np.linspace(-2000, -1990, 801))
        assert w.max() <= S.w_max[i] * (1 + 1e-9)
    # at PCV1 one radiated wave dominates: far behind, it nearly reaches the supremum
    w = steady_deflection(CASE2, 0.149, np.linspace(-2000, -1996, 801))
    assert w.max() >= 0.99 * S.w_max[0]


def test_sweep_matches_lightly_damped_limit():
    """The radiation-limit sweep is the limit of small damping (Case 3 near PCV1)."""
    al = np.array([0.39, 0.4])
    S0 = parametric_sweep(CASE3, al, progress=False)
    S1 = parametric_sweep(CASE3.with_damping("1e-6"), al, progress=False)
    assert S1.w_active == pytest.approx(S0.w_active, rel=1e-3)
    assert S1.w_max == pytest.approx(S0.w_max, rel=2e-2)


# ---------------------------------------------------------- pseudocritical velocities
def test_table3_case2_pcvs():
    """Case 2: PCV1 ≈ 0.149 (AP 0.148), PCV2 ≈ 0.599 (AP 0.581), both ambiguous (Sec. 5.3)."""
    ref = TABLE3_PCV["case2"]
    A = pseudocritical_velocities(CASE2, alpha_range=(0.1, 0.7))
    p1, p2 = A.by_label("PCV1"), A.by_label("PCV2")
    assert p1.kind == p2.kind == "PCV"
    for it, key in ((p1, "PCV1"), (p2, "PCV2")):
        gm, gn, ga = it.grid_alphas  # on the paper's α-step 0.001
        assert gm == pytest.approx(ref[key], abs=1e-9)
        assert gn == pytest.approx(ref[key], abs=1e-9)
        assert ga == pytest.approx(ref[key + "_active_point"], abs=1e-9)
        assert round(it.alpha_max, 3) == ref[key] and round(it.alpha_min, 3) == ref[key]
        assert it.ambiguous
    assert A.params.undamped


def test_table3_case3_pcv():
    """Case 3: PCV1 ≈ 0.404, all extremes at the same α to 0.001 (not ambiguous)."""
    A = pseudocritical_velocities(CASE3, alpha_range=(0.35, 0.5))
    p = A.by_label("PCV1")
    assert round(p.alpha, 3) == TABLE3_PCV["case3"]["PCV1"]
    assert p.grid_alphas == pytest.approx((TABLE3_PCV["case3"]["PCV1"],) * 3, abs=1e-12)
    assert all(round(a, 3) == 0.404 for a in (p.alpha_max, p.alpha_min, p.alpha_active))
    assert not p.ambiguous


@pytest.mark.slow
def test_table3_case4_pcv():
    """Case 4 (α-step 1e-4 as the paper): max at 0.3037 and 0.3291, min at 0.3288, AP at 0.2932."""
    ref = TABLE3_PCV["case4"]
    A = pseudocritical_velocities(CASE4, alpha_range=(0.25, 0.4), step=1e-4, refine=1e-5)
    p = A.by_label("PCV1")
    lo, hi = ref["PCV1_range"]
    assert lo - 2e-4 <= p.alpha <= hi + 2e-4
    grid = {c: [e.grid_alpha for e in p.extremes if e.curve == c] for c in ("max", "min", "active")}
    big = [e for e in p.extremes if e.curve == "max" and e.value > 33.9]  # the two leading maxima
    maxima = sorted(e.grid_alpha for e in big)
    assert maxima[0] == pytest.approx(ref["extremes"][0], abs=2e-4)
    assert min(abs(m - ref["extremes"][1]) for m in maxima[1:]) <= 2e-4
    assert p.grid_alphas[1] == pytest.approx(ref["extremes"][2], abs=2e-4)
    assert p.grid_alphas[2] == pytest.approx(ref["extremes"][3], abs=1e-9)
    assert p.ambiguous and grid["active"]


def test_cvs_in_the_analysis_are_table3():
    A = pseudocritical_velocities(CASE3, alpha_range=(0.38, 0.78), step=4e-3)
    got = [(round(it.alpha, 3), it.kind) for it in A if it.kind != "PCV"]
    assert got == [(a, k) for a, k in TABLE3_RESONANCES["case3"]]
    assert [it.label for it in A] == ["PCV1", "CV2", "FCV", "CV3"]


def test_pseudocritical_arguments():
    with pytest.raises(ValueError, match="damping"):
        pseudocritical_velocities(CASE3, damping=-1)
    with pytest.raises(ValueError, match="alpha_range"):
        pseudocritical_velocities(CASE3, alpha_range=(0.5, 0.4))
    with pytest.raises(ValueError, match="step"):
        pseudocritical_velocities(CASE3, step=0)


# -------------------------------------------------------------- exact candidates
@pytest.mark.parametrize("case", ["case1", "case2", "case3", "case4"])
def test_candidate_count_completes_five(case):
    """ηs = 0: #resonances + 2 #candidates = 5 (the 'missing' critical velocities)."""
    n_res = len(TABLE3_RESONANCES[case])
    cands = pseudocritical_candidates(TrackParams.preset(case))
    assert n_res + 2 * len(cands) == 5


@pytest.mark.parametrize("case,key,alpha_range", [
    ("case2", "PCV1", (0.12, 0.18)), ("case2", "PCV2", (0.54, 0.65)), ("case3", "PCV1", (0.37, 0.43))])
def test_candidates_explain_the_sweep(case, key, alpha_range):
    """Every extreme of the sweep in a PCV region lies within Re α ± 3|Im α| of its candidate."""
    P = TrackParams.preset(case)
    A = pseudocritical_velocities(P, alpha_range=alpha_range)
    it = A.by_label(key)
    c = next(c for c in pseudocritical_candidates(P) if abs(c.alpha_re - it.alpha) < 0.05)
    lo, hi = c.window
    for a in (it.alpha_max, it.alpha_min, it.alpha_active):
        assert lo - 1e-4 <= a <= hi + 1e-4
    assert abs(c.alpha_re - TABLE3_PCV[case][key]) <= (hi - lo) / 2 + 5e-4  # paper: 3 decimals


def test_candidates_precision():
    """Two precisions agree; Case 3's candidate is 0.4038633862 + 2.28626e-5 i."""
    a = pseudocritical_candidates(CASE3, digits=15)[0].alpha
    b = pseudocritical_candidates(CASE3, digits=40)[0].alpha
    assert abs(a - b) < 1e-14
    assert abs(complex(a) - (0.40386338620305179 + 2.2862616482038669e-5j)) < 1e-12


def test_candidates_beyond_python_int_str_limit():
    """digits = 5000 (accepted by check_digits) works: the ball midpoints are read into mpmath
    from their binary mantissa, not a 5000-digit string (Python's 4300-digit limit)."""
    P = TrackParams.preset("case2")
    hi = pseudocritical_candidates(P, digits=5000)
    lo = pseudocritical_candidates(P, digits=1000)
    assert len(hi) == len(lo) == 2
    with mpmath.workprec(17000):
        for a, b in zip(lo, hi):
            assert abs(a.alpha - b.alpha) < mpmath.mpf(10) ** -990
            assert mpmath.mpf(10) ** -4990 < abs(b.alpha.imag)     # not rounded to 1000 digits


def test_candidates_exclude_the_shear_asymptote_pair():
    """Track (ηs = 0.7): three near-real complex roots, the one near √(ηs/μb) excluded."""
    P = TrackParams.preset("track")
    c = pseudocritical_candidates(P)
    assert len(c) == 2
    assert all(abs(x.alpha_re - float(np.sqrt(0.7 / 16))) > 0.05 for x in c)


@pytest.mark.slow
@pytest.mark.parametrize("j", range(1, 11))
def test_kappa_family_candidates_vs_sweep(j):
    """Fig. 5 family (κp = 0.8 j, undamped): two candidates; each window holds a sweep extreme."""
    P = TrackParams.preset("track").with_(kappa_p=Fraction(4, 5) * j).undamped_copy()
    cands = pseudocritical_candidates(P)
    assert len(cands) == 2
    A = pseudocritical_velocities(P, alpha_range=(0.15, 0.9), step=2e-3)
    for label in ("PCV1", "PCV2"):
        it = A.by_label(label)
        assert it.alpha_max is not None and it.alpha_active is not None


@settings(max_examples=25)
@given(track_params(damping=None, eta_N=(0, 0), eta_s=(0, 0)))
def test_candidates_complete_the_resonances_symmetric(P):
    """ηs = ηN = 0: the resultant is even in ᾱ, so #resonances + 2 #candidates = 5."""
    from trackstab_exact.resonance import critical_velocities

    assert len(critical_velocities(P, 10)) + 2 * len(pseudocritical_candidates(P)) == 5


@pytest.mark.parametrize("preset", ["case2", "case4", "track"])
def test_candidates_are_complex_double_roots(preset):
    """At each candidate (α, p): d3st = ∂d3st/∂p = 0 (undamped), i.e. dα/dp = 0 on the
    dispersion relation — checked by direct evaluation of the generated d3st (mpmath, 30 digits)."""
    P = TrackParams.preset(preset).undamped_copy()
    with mpmath.workdps(30):
        for c in pseudocritical_candidates(P, digits=25):
            Pm = P.as_tuple(lambda f: mpmath.mpf(f.numerator) / f.denominator)
            co = gen.d3st(c.alpha, *Pm, I=mpmath.mpc(0, 1))
            f = sum(x * c.p ** k for k, x in enumerate(co))
            df = sum(k * x * c.p ** (k - 1) for k, x in enumerate(co) if k)
            scale = sum(abs(x) * abs(c.p) ** k for k, x in enumerate(co))
            assert abs(f) < 1e-18 * scale
            assert abs(df) * abs(c.p) < 1e-18 * scale
            assert 0 < c.alpha.imag < c.alpha.real
