"""Tests of trackstab_exact.equivalent_flexibility: K(ξ, q) by residues (Eqs. 37–38, Sec. 3.1–3.2)."""

from __future__ import annotations

from fractions import Fraction

import flint
import mpmath
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from strategies import track_params
import trackstab_exact as ts
from trackstab_exact import GaussianRational, TrackParams
from trackstab_exact import polynomials as gen
from trackstab_exact.equivalent_flexibility import (
    FLEXIBILITY_STATS,
    PoleOnRealAxisError,
    flexibility,
    residue_integral,
    working_precision,
)


def _mpf(f: Fraction):
    return mpmath.mpf(f.numerator) / f.denominator


def quad_K(params, alpha, q, xi=0, dps=40):  # q: Fraction, or a complex (re, im) pair of them
    """Direct quadrature of Eq. 37 on the real p-line (mpmath.quad), split at the poles' real parts."""
    with mpmath.workdps(dps):
        P = params.as_tuple(_mpf)
        a = _mpf(Fraction(alpha))
        qq = mpmath.mpc(*(_mpf(Fraction(x)) for x in q)) if isinstance(q, tuple) else mpmath.mpc(_mpf(Fraction(q)))
        c3 = [mpmath.mpc(c) for c in gen.d3(qq, a, *P)]
        c2 = [mpmath.mpc(c) for c in gen.d2(qq, a, *P)]
        while c3 and c3[-1] == 0:
            c3.pop()
        # pole real parts, from the package-independent mpmath polyroots
        rts = mpmath.polyroots(c3[::-1], maxsteps=400, extraprec=4 * dps)
        xi_m = _mpf(Fraction(xi))

        def f(p):
            return mpmath.polyval(c2[::-1], p) / mpmath.polyval(c3[::-1], p) * mpmath.expj(p * xi_m)

        pts = sorted({mpmath.re(r) for r in rts})
        # refine around each pole at the scale of its distance to the axis
        nodes = []
        for r in rts:
            w = abs(mpmath.im(r))
            nodes += [mpmath.re(r) - 10 * w, mpmath.re(r), mpmath.re(r) + 10 * w]
        nodes = sorted(set(nodes + pts))
        return mpmath.quad(f, [-mpmath.inf] + nodes + [mpmath.inf], maxdegree=10)


def acb_close(x, ref, rel):
    xm = complex(x.mid()) if isinstance(x, flint.acb) else complex(x)
    return abs(xm - complex(ref)) <= rel * abs(complex(ref))


# --------------------------------------------------------------------------- precision vs quadrature
@pytest.mark.parametrize("case,eta,alpha,q", [
    ("case1", "1e-2", "0.5", "0.3"),
    ("case3", "1e-2", "0.46369", "0.17"),
    ("case4", "1e-3", "0.45", "-0.8"),
    ("case2", "1e-3", "0.3", "0.55"),
    ("track", None, "0.9", "1.2"),
])
def test_precision_vs_quadrature(case, eta, alpha, q):
    P = TrackParams.preset(case)
    if eta is not None:
        P = P.with_damping(eta)
    K = flexibility(P, alpha, q, digits=25)
    ref = quad_K(P, alpha, q, dps=40)
    with mpmath.workdps(40):
        err = abs(mpmath.mpc(K.real.mid().str(40, radius=False), K.imag.mid().str(40, radius=False)) - ref) / abs(ref)
    assert err < mpmath.mpf(10) ** -24
    # the ball is tight enough for 25 digits
    assert K.rel_accuracy_bits() >= 25 * 3.32


@pytest.mark.parametrize("case,eta", [("case3", "1e-3"), ("case1", None)])
def test_complex_q_vs_quadrature(case, eta):
    # the inverse-Laplace contour runs at Im q = -a < 0: poles leave the real axis even undamped
    P = TrackParams.preset(case)
    if eta is not None:
        P = P.with_damping(eta)
    q = (Fraction("0.4"), Fraction("-0.05"))
    K = flexibility(P, "0.46", GaussianRational(*q), digits=25)
    ref = quad_K(P, "0.46", q, dps=40)
    with mpmath.workdps(40):
        err = abs(mpmath.mpc(K.real.mid().str(40, radius=False), K.imag.mid().str(40, radius=False)) - ref) / abs(ref)
    assert err < mpmath.mpf(10) ** -24
    Kf = flexibility(P, 0.46, np.array([0.4 - 0.05j]))
    Kb = flexibility(P, Fraction(0.46), GaussianRational(Fraction(0.4), Fraction(-0.05)), digits=20)
    assert abs(Kf[0] - complex(Kb.mid())) <= 1e-10 * abs(complex(Kb.mid()))


@pytest.mark.parametrize("digits", [15, 30, 100])
def test_precision_convergence_and_ball_width(digits):
    P = TrackParams.preset("case3").with_damping("1e-2")
    for xi in ("0", "0.6"):
        res = flexibility(P, "0.46369", "0.2", xi=xi, digits=digits, derivative="both")
        ref = flexibility(P, "0.46369", "0.2", xi=xi, digits=digits + 30, derivative="both")
        for x, r in zip(res, ref):  # K, ∂K/∂q, ∂K/∂α
            assert x.rel_accuracy_bits() >= digits * 3.32
            assert x.overlaps(r)
            with working_precision(digits * 4 + 100):
                assert abs(x.mid() - r.mid()) / abs(r.mid()) < flint.arb(10) ** (-digits)
        # the returned ball is not wastefully narrow either (no runaway precision)
        assert res[0].rel_accuracy_bits() <= (digits + 40) * 3.33


#: Table 2 tracks at damping 1e-6 with (α, q) where two poles of the upper half plane nearly
#: coincide: (μs, μb, κp, κb, ηs), α, q, the poles' distance
NEAR_DOUBLE = [
    (("4.366", "2.685", "0.1432", "0.08644", "37.96"), Fraction(1, 10), 27.535249747946864, 2e-7),
    (("5.819", "4.525", "0.03313", "0.05577", "47.99"), Fraction(0.48),
     Fraction(1273267605655653, 70368744177664), 1.7e-9),
]


@pytest.mark.parametrize("digits", [9, 30, 60])
@pytest.mark.parametrize("track,alpha,q,apart", NEAR_DOUBLE)
def test_balls_converge_next_to_a_near_double_pole(track, alpha, q, apart, digits):
    """Where two poles of the upper half plane lie ``apart`` (p ≈ −7.5212826 and −6.5146732),
    Newton from float seeds (accurate to about √ε there) first converges linearly, its steps
    shrinking by a factor of about 0.5–0.6, then quadratically: the balls reach their digits and
    agree across precisions and with the float tier."""
    mu_s, mu_b, kp, kb, eta_s = (Fraction(x) for x in track)
    P = TrackParams.preset("case3").with_damping("1e-6").with_(
        mu_s=mu_s, mu_b=mu_b, kappa_p=kp, kappa_b=kb, eta_s=eta_s)
    K = flexibility(P, alpha, q, digits=digits)
    ref = flexibility(P, alpha, q, digits=digits + 20)
    assert K.rel_accuracy_bits() >= digits * 3.32 and K.overlaps(ref)
    Kf = flexibility(P, alpha, np.array([float(q)]), rtol=1e-8)[0]
    assert abs(Kf - complex(ref.mid())) <= 1e-8 * abs(complex(ref.mid()))


def test_precision_restores_context():
    old = flint.ctx.prec
    P = TrackParams.preset("case2").with_damping("1e-2")
    flexibility(P, "0.3", "0.5", digits=50)
    assert flint.ctx.prec == old


# --------------------------------------------------------------------------- identities
def test_symmetry_real_q():
    P = TrackParams.preset("case4").with_damping("1e-3")
    q = np.linspace(0.01, 3, 50)
    Kp = flexibility(P, 0.44, q)
    Km = flexibility(P, 0.44, -q)
    np.testing.assert_allclose(Km, np.conj(Kp), rtol=1e-10)
    a = flexibility(P, "0.44", "0.7", digits=30)
    b = flexibility(P, "0.44", "-0.7", digits=30)
    assert b.overlaps(a.conjugate())


@given(track_params(damping=None, eta_N=(0, 0), eta_s=(0, 0)))
@settings(max_examples=15)
def test_static_limit_kappa_eff(P):
    # α → 0 (here α = 0), no damping, ηs = 0: 4 K(0,0)/π = κ_eff^(-3/4)
    K = flexibility(P, 0, 0, digits=20)
    ke = P.kappa_eff
    with working_precision(100):
        expect = flint.arb(flint.fmpq(ke.numerator, ke.denominator)) ** flint.arb("-0.75")
        val = 4 * K / flint.arb.pi()
        assert abs(val.imag.mid()) < 1e-18
        assert abs(val.real.mid() - expect.mid()) < 1e-18 * expect.mid()
    # and continuously: small α is close to it
    K2 = flexibility(P, 1e-4, 0.0, radiation=True)
    assert abs(4 * K2 / np.pi - float(expect.mid())) < 1e-3 * float(expect.mid())


@given(track_params(damping=(1e-6, 1e-1), allow_buckled=False), st.floats(0.05, 5))
@settings(max_examples=20)
def test_identities_property(P, alpha):
    """Over Table 2: K(0, −q) = conj K(0, q) for real q, and K decays for large |q| (the beam
    term alone gives |q|^(-3/2))."""
    qs = np.linspace(0.01, 5, 23)
    a = flexibility(P, alpha, qs)
    b = flexibility(P, alpha, -qs)
    assert np.max(np.abs(b - np.conj(a)) / np.abs(a)) < 1e-9
    big = np.abs(flexibility(P, alpha, np.array([1e3, 1e4, 1e5])))
    assert big[2] < big[1] < big[0]
    assert big[2] * 1e5 ** 1.5 < 2 * big[0] * 1e3 ** 1.5  # no slower than |q|^(-3/2)
    # the same symmetry in precision mode (balls overlap)
    qq = Fraction(qs[7])
    ka = flexibility(P, Fraction(alpha), qq, digits=20)
    kb = flexibility(P, Fraction(alpha), -qq, digits=20)
    assert kb.overlaps(ka.conjugate())


def test_decay_large_q():
    P = TrackParams.preset("case1").with_damping("1e-2")
    q = np.array([10.0, 100.0, 1000.0, 10000.0])
    K = np.abs(flexibility(P, 0.6, q))
    assert np.all(np.diff(K) < 0)
    assert K[-1] < 1e-3 * K[0]


# --------------------------------------------------------------------------- float vs precision
@given(track_params(damping=(1e-10, 1e-1), allow_buckled=False),
       st.floats(0.05, 5),
       st.floats(-5, 5))
@settings(max_examples=25)
def test_float_matches_precision_or_falls_back(P, alpha, q):
    FLEXIBILITY_STATS.reset()
    (K,), info = flexibility(P, np.array([alpha]), np.array([q]), return_info=True)
    ref = flexibility(P, Fraction(alpha), Fraction(q), digits=15)
    # binary floats are read exactly by the float path: compare at the same exact point
    assert info.tier[0] in (1, 2, 3)
    assert info.fallback[0] == (info.tier[0] == 3)
    # the estimate of the accepted tier is within tolerance, and the value agrees
    assert info.rel_error[0] <= 1e-10
    assert acb_close(K, ref.mid(), 1e-10)
    if info.tier[0] == 1:
        assert info.rel_error_float64[0] <= 1e-10


def test_derivatives_vs_finite_differences():
    P = TrackParams.preset("case3").with_damping("1e-2")
    a, q = Fraction("0.45"), Fraction("0.3")
    K, Kq, Ka = flexibility(P, a, q, digits=30, derivative="both")
    h = Fraction(1, 10**12)
    fd_q = (flexibility(P, a, q + h, digits=40) - flexibility(P, a, q - h, digits=40)) / (2 * flint.arb(flint.fmpq(1, 10**12)))
    fd_a = (flexibility(P, a + h, q, digits=40) - flexibility(P, a - h, q, digits=40)) / (2 * flint.arb(flint.fmpq(1, 10**12)))
    assert abs(complex(fd_q.mid()) - complex(Kq.mid())) < 1e-15 * abs(complex(Kq.mid()))
    assert abs(complex(fd_a.mid()) - complex(Ka.mid())) < 1e-15 * abs(complex(Ka.mid()))
    Kf, Kqf, Kaf = flexibility(P, 0.45, 0.3, derivative="both")
    assert abs(Kqf - complex(Kq.mid())) < 1e-9 * abs(complex(Kq.mid()))
    assert abs(Kaf - complex(Ka.mid())) < 1e-9 * abs(complex(Ka.mid()))


# --------------------------------------------------------------------------- real-axis poles
def test_undamped_real_pole_raises_and_radiation():
    P = TrackParams.preset("case1")  # undamped
    with pytest.raises(PoleOnRealAxisError):
        flexibility(P, "0.5", "0.3", digits=20)
    Kr = flexibility(P, "0.5", "0.3", digits=20, radiation=True)
    # the radiation limit is the limit of vanishing damping
    Ks = flexibility(P.with_damping("1e-12"), "0.5", "0.3", digits=20)
    assert abs(complex(Kr.mid()) - complex(Ks.mid())) < 1e-9 * abs(complex(Kr.mid()))


# --------------------------------------------------------------------------- residue_integral
def test_residue_integral_simple():
    # ∫ dp/(p^2+1) = π
    v = residue_integral([1], [1, 0, 1], digits=30)
    with working_precision(200):
        assert abs(v - flint.arb.pi()) < flint.arb("1e-29")
        assert v.rel_accuracy_bits() >= 30 * 3.32
    assert abs(residue_integral([1], [1, 0, 1]) - np.pi) < 1e-14
    # ∫ e^{ipξ}/(p^2+1) dp = π e^{-|ξ|}
    for xi in (2, -2):
        v = residue_integral([1], [1, 0, 1], xi=xi)
        assert abs(v - np.pi * np.exp(-2)) < 1e-14
    with pytest.raises(ValueError):
        residue_integral([0, 1], [1, 0, 1])


def test_bad_input():
    P = TrackParams.preset("case1").with_damping("1e-2")
    with pytest.raises(ValueError, match="alpha"):
        flexibility(P, float("nan"), 0.3)
    with pytest.raises(ValueError, match="q"):
        flexibility(P, 0.5, float("inf"))
    with pytest.raises(ValueError, match="digits"):
        flexibility(P, 0.5, 0.3, digits=0)
    with pytest.raises(ValueError, match="alpha"):
        flexibility(P, -0.5, 0.3, digits=10)


def test_residue_integral_batch_and_fallback():
    # batch: ∫ dp / ((p - a)(p - conj a)) for a = x + i y, y > 0 is π / y
    y = np.array([1.0, 1e-3, 1e-9])
    a = 0.3 + 1j * y
    num = [1.0]
    den = [a * np.conj(a), -(a + np.conj(a)), np.ones_like(y)]
    FLEXIBILITY_STATS.reset()
    v = residue_integral(num, den)
    np.testing.assert_allclose(v[:2], np.pi / y[:2], rtol=1e-10)
    # every value is the integral for the float coefficients read exactly (binary): at y = 1e-9
    # 0.09 + y² rounds to 0.09, a different polynomial than the one meant
    def exact(x):
        x = complex(x)
        return GaussianRational(Fraction(x.real), Fraction(x.imag))

    for i in range(3):
        ref = residue_integral([Fraction(1)], [exact(c[i]) for c in den], digits=20)
        assert abs(v[i] - complex(ref.mid())) <= 1e-10 * abs(complex(ref.mid()))
    # the last point (poles 1e-9 from the axis) is in reach of float64; the exact binary
    # coefficients of a near-double real pair are not, and must be recomputed
    b = 1e-13
    den2 = [0.09 + b * b, -0.6, 1.0]  # roots 0.3 ± i b
    FLEXIBILITY_STATS.reset()
    v2 = residue_integral([1.0], den2)
    ref = residue_integral([Fraction(x) for x in [1.0]], [Fraction(x) for x in den2], digits=20)
    assert abs(v2 - complex(ref.mid())) <= 1e-10 * abs(complex(ref.mid()))
    assert FLEXIBILITY_STATS.fallback_points == 1


def test_residue_integral_radiation_rule():
    # den = (p - 1.3 - iη)(p + 0.7 + iη) at η = 0, ∂den/∂η = -2i: the pole at 1.3 moves up,
    # the one at -0.7 down, so the limit is 2πi / (1.3 + 0.7) = πi
    den = ["-0.91", "-0.6", "1"]
    with pytest.raises(PoleOnRealAxisError):
        residue_integral([1], den, digits=15)
    r = residue_integral([1], den, digits=20, radiation_dir=[-2j])
    with working_precision(100):
        assert abs(r - flint.acb(0, 1) * flint.arb.pi()) < flint.arb("1e-19")
    rf = residue_integral([1], [-0.91, -0.6, 1], radiation_dir=[-2j])
    assert abs(rf - 1j * np.pi) < 1e-13
    # and it is the limit of small damping
    eta = 1e-7
    dd = [(-1.3 - 1j * eta) * (0.7 + 1j * eta), (-1.3 - 1j * eta) + (0.7 + 1j * eta), 1]
    assert abs(residue_integral([1], dd) - 1j * np.pi) < 1e-6


# --------------------------------------------------------------------------- ξ ≠ 0
def quad_K_xi(params, alpha, q, xi, dps=25, L=40):
    """Eq. 37 at ξ ≠ 0 by quadrature: [-L, L] in pieces of 1/2 and at the poles' real parts; the
    tails |p| > L along vertical rays p = ±L ± it into the half plane where e^{ipξ} decays (no
    poles beyond |Re p| = L), where the integrand decays exponentially."""
    with mpmath.workdps(dps):
        P = params.as_tuple(_mpf)
        a = _mpf(Fraction(alpha))
        qq = mpmath.mpc(_mpf(Fraction(q)))
        c3 = [mpmath.mpc(c) for c in gen.d3(qq, a, *P)]
        c2 = [mpmath.mpc(c) for c in gen.d2(qq, a, *P)]
        x = _mpf(Fraction(xi))

        def f(p):
            return mpmath.polyval(c2[::-1], p) / mpmath.polyval(c3[::-1], p) * mpmath.expj(p * x)

        rts = mpmath.polyroots(c3[::-1], maxsteps=400, extraprec=4 * dps)
        assert all(abs(mpmath.re(r)) < L for r in rts)
        grid = {mpmath.mpf(k) / 2 for k in range(-2 * L, 2 * L + 1)}
        nodes = sorted({mpmath.re(r) for r in rts} | grid)
        mid = mpmath.quad(f, nodes, maxdegree=10)
        d = mpmath.j if x > 0 else -mpmath.j
        tail_r = mpmath.quad(lambda t: f(L + d * t) * d, [0, 1, 10, mpmath.inf])
        tail_l = -mpmath.quad(lambda t: f(-L + d * t) * d, [0, 1, 10, mpmath.inf])
        return mid + tail_r + tail_l


@pytest.mark.parametrize("xi", ["1.5", "-0.7"])
def test_xi_nonzero_vs_quadrature(xi):
    P = TrackParams.preset("case3").with_damping("1e-2")
    K = flexibility(P, "0.46", "0.35", xi=xi, digits=20)
    ref = quad_K_xi(P, "0.46", "0.35", xi)
    assert acb_close(K, complex(ref), 1e-11)
    Kf = flexibility(P, 0.46, 0.35, xi=float(xi))
    assert abs(Kf - complex(K.mid())) <= 1e-10 * abs(complex(K.mid()))


def test_xi_derivatives_vs_finite_differences():
    P = TrackParams.preset("track")
    a, q, xi = Fraction("0.9"), Fraction("0.4"), Fraction("0.8")
    K, Kq, Ka = flexibility(P, a, q, xi=xi, digits=30, derivative="both")
    h = Fraction(1, 10**15)
    with working_precision(200):
        hb = flint.arb(flint.fmpq(1, 10**15))
        fq = (flexibility(P, a, q + h, xi=xi, digits=45) - flexibility(P, a, q - h, xi=xi, digits=45)) / (2 * hb)
        fa = (flexibility(P, a + h, q, xi=xi, digits=45) - flexibility(P, a - h, q, xi=xi, digits=45)) / (2 * hb)
        assert abs(fq - Kq) < 1e-20 * abs(Kq)
        assert abs(fa - Ka) < 1e-20 * abs(Ka)
    Kf, Kqf, Kaf = flexibility(P, 0.9, 0.4, xi=0.8, derivative="both")
    assert abs(Kqf - complex(Kq.mid())) < 1e-9 * abs(complex(Kq.mid()))
    assert abs(Kaf - complex(Ka.mid())) < 1e-9 * abs(complex(Ka.mid()))


def test_xi_symmetry_and_decay():
    # K(ξ, −q) = conj K(ξ, q) for real ξ, q; K decays with |ξ|
    P = TrackParams.preset("case2").with_damping("1e-2")
    for xi in (0.5, -2.0):
        a = flexibility(P, 0.3, 0.8, xi=xi)
        b = flexibility(P, 0.3, -0.8, xi=xi)
        assert abs(b - np.conj(a)) < 1e-12 * abs(a)
    # the slowest decay is e^(-ξ min Im p_k) with Im p_k ~ damping: here ~ 0.005
    vals = [abs(flexibility(P, 0.3, 0.8, xi=x)) for x in (0.0, 1e3, 1e4)]
    assert vals[2] < 1e-6 * vals[0]


# --------------------------------------------------------------------------- degree drops
def test_degree_drop_mu_b_alpha2_eq_eta_s():
    # μb α² = ηs exactly: d3 has degree 7 (one pole went to infinity); K is continuous there
    P = TrackParams.preset("track").with_(eta_s=4)  # μb = 16 → α = 1/2
    a = Fraction(1, 2)
    K = flexibility(P, a, "0.3", digits=25)
    ref = quad_K(P, a, Fraction("0.3"), dps=35)
    assert acb_close(K, complex(ref), 1e-20)
    for d in (Fraction(1, 10**8), -Fraction(1, 10**8)):
        Kd = flexibility(P, a + d, "0.3", digits=25)
        assert acb_close(Kd, complex(K.mid()), 1e-6)
    Kf = flexibility(P, np.array([0.5, 0.5 + 1e-9, 0.3]), 0.3)
    assert abs(Kf[0] - complex(K.mid())) < 1e-10 * abs(complex(K.mid()))
    assert abs(Kf[1] - complex(K.mid())) < 1e-6 * abs(complex(K.mid()))


def test_degree_drop_alpha_zero():
    P = TrackParams.preset("case4").with_damping("1e-2").with_(eta_s="0.5")
    K = flexibility(P, 0, "0.2", digits=25)
    ref = quad_K(P, 0, Fraction("0.2"), dps=35)
    assert acb_close(K, complex(ref), 1e-20)
    Kf = flexibility(P, 0.0, 0.2)
    assert abs(Kf - complex(K.mid())) < 1e-10 * abs(complex(K.mid()))
    Ks = flexibility(P, Fraction(1, 10**9), "0.2", digits=25)
    assert acb_close(Ks, complex(K.mid()), 1e-6)


# --------------------------------------------------------------------------- close poles
def _track_double_root():
    """(p0, α0) with d3st = ∂p d3st = 0 for the undamped track (Sec. 5.2: ≈ (1.456, 0.983))."""
    P0 = TrackParams.preset("track").undamped_copy()
    with mpmath.workdps(40):
        Pm = P0.as_tuple(_mpf)

        def F(p, a):
            c = [mpmath.re(x) for x in gen.d3st(a, *Pm)]
            dc = [k * c[k] for k in range(1, len(c))]
            return mpmath.polyval(c[::-1], p), mpmath.polyval(dc[::-1], p)

        p0, a0 = mpmath.findroot(F, (mpmath.mpf("1.456"), mpmath.mpf("0.983")))
        return Fraction(mpmath.nstr(p0, 35)), Fraction(mpmath.nstr(a0, 35))


def test_close_poles_near_double_root():
    p0, a0 = _track_double_root()
    assert abs(float(a0) - 0.983) < 5e-4 and abs(float(p0) - 1.456) < 5e-4
    prev = None
    for k in (2, 4, 6, 8, 10):
        eta = Fraction(1, 10**k)
        P = TrackParams.preset("track").undamped_copy().with_damping(eta)
        for da in (Fraction(0), Fraction(1, 10**6)):
            al = a0 + da
            K30 = flexibility(P, al, 0, digits=30)
            K60 = flexibility(P, al, 0, digits=60)
            assert K30.rel_accuracy_bits() >= 30 * 3.32 and K30.overlaps(K60)
            # float (exact binary α) against precision at the same α
            (Kf,), info = flexibility(P, np.array([float(al)]), np.array([0.0]), return_info=True)
            Kx = flexibility(P, Fraction(float(al)), 0, digits=20)
            assert abs(Kf - complex(Kx.mid())) <= 1e-10 * abs(complex(Kx.mid()))
            if da == 0:
                # at the double root the poles split like √η, K grows like η^(-1/2)
                cur = complex(K30.mid()) * float(eta) ** 0.5
                if prev is not None and k >= 6:
                    assert abs(cur - prev) < 1e-2 * abs(cur)
                prev = cur
    # a pair of poles near the double root, on opposite sides: small q next to resonance
    P = TrackParams.preset("track").undamped_copy().with_damping("1e-10")
    Kq = flexibility(P, a0, Fraction(1, 10**7), digits=40)
    Kq2 = flexibility(P, a0, Fraction(1, 10**7), digits=80)
    assert Kq.overlaps(Kq2) and Kq.rel_accuracy_bits() >= 40 * 3.32


def test_radiation_float_matches_precision():
    P = TrackParams.preset("case1")  # undamped
    q = np.array([0.3, 0.7, 1.9])
    Kf = flexibility(P, 0.5, q, radiation=True)
    for i, qq in enumerate(q):
        Kp = flexibility(P, Fraction(float(qq)), Fraction(1, 2), digits=15, radiation=True) if False else \
            flexibility(P, Fraction(1, 2), Fraction(float(qq)), digits=15, radiation=True)
        assert abs(Kf[i] - complex(Kp.mid())) <= 1e-10 * abs(complex(Kp.mid()))
    with pytest.raises(PoleOnRealAxisError):
        flexibility(P, 0.5, q)


def test_double_pole_at_complex_q_branch_point():
    """Two p-poles merge at a complex q* (a branch point of K in q): K stays certified next to it."""
    P = TrackParams.preset("track").with_damping("1e-2")
    with mpmath.workdps(50):
        Pm = P.as_tuple(_mpf)
        al = mpmath.mpf("0.983")

        def F(p, q):
            c = gen.d3(q, al, *Pm)
            dc = [k * c[k] for k in range(1, len(c))]
            return mpmath.polyval(c[::-1], p), mpmath.polyval(dc[::-1], p)

        p0, q0 = mpmath.findroot(F, (mpmath.mpc(1.456, 0.01), mpmath.mpc(0.0, 0.01)))
        qre, qim = Fraction(mpmath.nstr(mpmath.re(q0), 45)), Fraction(mpmath.nstr(mpmath.im(q0), 45))
    assert abs(complex(p0) - 1.4556) < 5e-3 and abs(complex(q0)) < 0.02
    vals = []
    for d in (Fraction(1, 10**8), Fraction(1, 10**20)):
        qq = GaussianRational(qre + d, qim)
        K30 = flexibility(P, Fraction("0.983"), qq, digits=30)
        K60 = flexibility(P, Fraction("0.983"), qq, digits=60)
        assert K30.overlaps(K60) and K30.rel_accuracy_bits() >= 30 * 3.32
        Kf, info = flexibility(P, 0.983, np.array([complex(qq)]), return_info=True)
        Kx = flexibility(P, Fraction(0.983), GaussianRational(Fraction(complex(qq).real), Fraction(complex(qq).imag)),
                         digits=20)
        assert abs(Kf[0] - complex(Kx.mid())) <= 1e-10 * abs(complex(Kx.mid()))
        vals.append(complex(K30.mid()))
    # K is continuous at the branch point when the merging pair lies on one side (here both below)
    assert abs(vals[0] - vals[1]) < 1e-4 * abs(vals[1])


def test_float_info_diagnostics():
    P = TrackParams.preset("case1").with_damping("1e-2")
    K, info = flexibility(P, 0.5, np.linspace(-2, 2, 300), return_info=True)
    assert np.all(info.tier == 1) and info.n_fallback == 0
    assert np.all(info.rel_error <= 1e-10)
    assert np.all(info.min_im_margin >= 4) and np.all(info.min_separation >= 50)
    assert np.all(info.cancellation >= 1 - 1e-12)
    # at the double root of the undamped track with η = 1e-10 the float64 estimate fails and
    # the point is recomputed (tier 3); the value is still right (see test_close_poles...)
    p0, a0 = _track_double_root()
    Pt = TrackParams.preset("track").undamped_copy().with_damping("1e-10")
    FLEXIBILITY_STATS.reset()
    (Kt,), it = flexibility(Pt, np.array([float(a0)]), np.array([0.0]), return_info=True)
    assert it.tier[0] == 3 and it.fallback[0] and not it.rel_error_float64[0] <= 1e-10
    assert FLEXIBILITY_STATS.fallback_points == 1 and FLEXIBILITY_STATS.precision_calls >= 1


# ----------------------------------------------------------------------------- single point and boxes
@given(track_params(damping=(1e-10, 1e-1), allow_buckled=False),
       st.floats(0.05, 5), st.floats(1e-4, 5), st.sampled_from([1e-6, 1e-10, 1e-12]))
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_point_path_matches_ball_path(P, alpha, q, rtol):
    """The single-point path (flexibility_point: float64 → longdouble → balls) and the ball path
    of flexibility(digits=…) agree to the error bound the point path states, for K and both
    derivatives, whichever tier answered; seeding with the poles of the answer changes nothing."""
    v = ts.flexibility_point(P, alpha, q, rtol=rtol)
    assert v.tier in (1, 2, 3) and v.rel_error <= rtol
    ref = ts.flexibility(P, Fraction(alpha), Fraction(q), digits=20, derivative="both")
    for x, b in zip((v.K, v.Kq, v.Ka), ref):
        exact = complex(b.mid())
        assert abs(x - exact) <= 2 * v.rel_error * abs(exact) + 1e-300
    if v.tier < 3:
        w = ts.flexibility_point(P, alpha, q, rtol=rtol, seeds=v.poles)
        assert abs(w.K - v.K) <= 2 * max(v.rel_error, w.rel_error) * abs(v.K)


def test_point_path_tiers_and_min_tier():
    """Next to a singular frequency at damping 1e-10 the float64 bound is too weak for 1e-10
    and the point path escalates; min_tier=3 goes straight to balls (certified)."""
    P = ts.TrackParams.preset("case1").with_damping("1e-10")
    loose = ts.flexibility_point(P, 0.1546, 0.005968679, rtol=1e-6)
    tight = ts.flexibility_point(P, 0.1546, 0.005968679, rtol=1e-10)
    balls = ts.flexibility_point(P, 0.1546, 0.005968679, min_tier=3, rtol=1e-12)
    assert loose.tier == 1 and tight.tier >= 2 and balls.tier == 3
    assert balls.guarantee == "certified ball" and loose.guarantee == "a-posteriori estimate"
    assert abs(loose.K - balls.K) <= 2 * loose.rel_error * abs(balls.K)
    assert abs(tight.K - balls.K) <= 2 * tight.rel_error * abs(balls.K)
    with pytest.raises(ValueError, match="min_tier"):
        ts.flexibility_point(P, 0.1546, 0.1, min_tier=4)
    with pytest.raises(ValueError, match="rtol"):
        ts.flexibility_point(P, 0.1546, 0.1, rtol=0)


@pytest.mark.parametrize("prec", [64, 128, 256])
def test_box_encloses_every_point_and_tightens(prec):
    """flexibility_box covers K, ∂K/∂q, ∂K/∂α at points drawn inside the box (the Jacobian of the
    Krawczyk test), and its width shrinks with the box (first order) at every precision."""
    P = ts.TrackParams.preset("case4").with_damping("1e-6")
    rng = np.random.default_rng(prec)
    widths = []
    for r in (1e-12, 1e-15):
        box = ts.flexibility_box(P, flint.arb("0.4517", r), flint.acb(flint.arb("0.05", r)), prec=prec)
        assert box is not None
        for _ in range(3):
            a = Fraction(0.4517 + r * rng.uniform(-0.9, 0.9))
            q = Fraction(0.05 + r * rng.uniform(-0.9, 0.9))
            ex = ts.flexibility(P, a, q, digits=15, derivative="both")
            assert all(b.contains(e) for b, e in zip(box, ex))
        widths.append(float(box[0].rad()))
    assert widths[1] < 1e-2 * widths[0]
    # a box across a pole collision is refused, not enclosed by nonsense
    Pc = ts.TrackParams.preset("case1").with_damping("1e-10")
    assert ts.flexibility_box(Pc, flint.arb("0.1535", 1e-3), flint.acb(flint.arb("0.0041715", 1e-6)),
                              prec=prec) is None
