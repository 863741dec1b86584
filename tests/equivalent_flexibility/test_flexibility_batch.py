"""Precision mode of K(ξ, q) on many points (Eq. 37): the float Newton discs of
equivalent_flexibility.float_discs and the balls of an array call, against single-point balls."""

from __future__ import annotations

from fractions import Fraction
import math

import flint
import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from trackstab_exact import GaussianRational, TrackParams
from trackstab_exact.equivalent_flexibility import FLEXIBILITY_STATS, flexibility
from trackstab_exact.equivalent_flexibility.float_discs import (
    coefficient_rows,
    disjoint_rows,
    newton_disc_radii,
    pole_seeds,
)
from trackstab_exact.equivalent_flexibility.model import model_for

CASES = {"case1": Fraction("0.5"), "case2": Fraction("0.3"), "case3": Fraction("0.46369"),
         "case4": Fraction("0.4517")}
#: α of the undamped track's double root d3st = ∂p d3st = 0 (Sec. 5.2), to 8 digits: at q → 0
#: two poles meet there (the singular frequency of the slices through the critical velocity)
TRACK_DOUBLE_ROOT_ALPHA = Fraction("0.98307466")


def _enough(K, digits) -> bool:
    """The ball is finite and its radius certifies ``digits`` significant digits."""
    if not K.is_finite():
        return False
    mid = abs(complex(K.mid()))
    rad = float(abs(K.real.rad()) + abs(K.imag.rad()))
    return mid > 0 and rad <= 10.0 ** -digits * mid


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=st.sampled_from(sorted(CASES) + ["track"]), k=st.integers(6, 10),
       da=st.integers(-40, 40), q0=st.integers(-250, 250), step=st.sampled_from([1, 7, 40]),
       digits=st.sampled_from([12, 30, 45]))
def test_array_balls_overlap_single_point_balls(case, k, da, q0, step, digits):
    """An array call (poles seeded together, float discs) gives balls that overlap the balls of
    single calls at the same digits and 20 digits more, each certifying the digits asked for;
    low damping 1e-6 … 1e-10, and the track's slice through its double root near q = 0."""
    if case == "track":
        P = TrackParams.preset("track").undamped_copy().with_damping(Fraction(1, 10 ** k))
        alpha = TRACK_DOUBLE_ROOT_ALPHA + Fraction(da, 10 ** 9)
        qs = [Fraction(q0 + j * step, 10 ** 6) for j in range(6)]
    else:
        P = TrackParams.preset(case).with_damping(Fraction(1, 10 ** k))
        alpha = CASES[case] + Fraction(da, 10 ** 4)
        qs = [Fraction(q0 + j * step, 100) for j in range(6)]
    FLEXIBILITY_STATS.reset()
    batch = flexibility(P, alpha, qs, digits=digits)
    assert FLEXIBILITY_STATS.float_disc_points >= 1
    for q, K in zip(qs, batch):
        assert _enough(K, digits), (q, K)
        one = flexibility(P, alpha, q, digits=digits)
        ref = flexibility(P, alpha, q, digits=digits + 20)
        assert _enough(one, digits) and _enough(ref, digits + 20)
        assert K.overlaps(one) and K.overlaps(ref), (q, K, one, ref)


def test_array_balls_through_every_path():
    """Points of one array call at a repeated q, at α = 0 (d3 of lower degree) and at complex q
    agree with single calls; the float discs answer the points of the real grid."""
    P = TrackParams.preset("case4").with_damping("1e-8")
    qs = [Fraction(1, 3), Fraction(1, 3), GaussianRational(Fraction(1, 2), Fraction(-1, 10)),
          Fraction(-3, 2), Fraction(7, 5)]
    for alpha in (Fraction("0.4517"), Fraction(0)):
        FLEXIBILITY_STATS.reset()
        batch = flexibility(P, alpha, qs, digits=30)
        assert FLEXIBILITY_STATS.float_disc_points >= 3
        for q, K in zip(qs, batch):
            one = flexibility(P, alpha, q, digits=30)
            assert _enough(K, 30) and K.overlaps(one)
    alphas = [Fraction("0.45"), Fraction("0.45"), Fraction("0.3")]
    batch = flexibility(P, alphas, Fraction(1, 4), digits=30)
    for a, K in zip(alphas, batch):
        assert K.overlaps(flexibility(P, a, Fraction(1, 4), digits=30))


def test_array_balls_with_derivatives_xi_and_radiation():
    """The same agreement for (K, ∂K/∂q, ∂K/∂α), for ξ < 0 (the poles of the lower half plane
    summed) and ξ > 0, and for the undamped model with the radiation rule (real poles)."""
    P = TrackParams.preset("case2").with_damping("1e-9")
    qs = [Fraction(k, 7) for k in range(-3, 4)]
    runs = [(P, {"derivative": "both"}), (P, {"xi": Fraction(-1, 2)}), (P, {"xi": Fraction(7, 10)}),
            (TrackParams.preset("case2").undamped_copy(), {"radiation": True})]
    for params, kw in runs:
        FLEXIBILITY_STATS.reset()
        batch = flexibility(params, Fraction("0.3"), qs, digits=25, **kw)
        assert FLEXIBILITY_STATS.float_disc_points >= 4, kw
        for q, B in zip(qs, batch):
            one = flexibility(params, Fraction("0.3"), q, digits=25, **kw)
            for x, y in zip(B if isinstance(B, tuple) else (B,), one if isinstance(one, tuple) else (one,)):
                assert _enough(x, 25) and x.overlaps(y), (kw, q, x, y)


def _exact_coefficients(model, alpha, q: Fraction):
    """The exact complex coefficients of d3 in p at (α, q), as Fraction pairs."""
    ex = model.alpha_numerators("d3", alpha)
    out = []
    for k in range(ex.degree() + 1):
        re = sum(Fraction(int(ex.re[k, i])) * q ** i for i in range(ex.re.shape[1]))
        im = sum(Fraction(int(ex.im[k, i])) * q ** i for i in range(ex.im.shape[1]))
        out.append((re / ex.denominator, im / ex.denominator))
    return out


@settings(max_examples=15, deadline=None)
@given(case=st.sampled_from(sorted(CASES)), k=st.integers(2, 10), num=st.integers(-3000, 3000),
       den=st.sampled_from([100, 700, 997, 4096]))
def test_float_coefficient_bounds_and_discs_hold(case, k, num, den):
    """|c_exact − C| ≤ δ entry by entry (exact rationals), and each proved float disc radius
    bounds the Newton inclusion radius n |f(z)/f'(z)| of the exact polynomial at its centre (balls
    at 300 bits), so it holds a root; the discs are tight (≪ the roots' distances)."""
    P = TrackParams.preset(case).with_damping(Fraction(1, 10 ** k))
    model = model_for(P)
    alpha = CASES[case]
    q = Fraction(num, den)
    deg = model.alpha_numerators("d3", alpha).degree()
    C, delta = coefficient_rows(model.alpha_polys_float("d3", alpha)[:deg + 1], np.array([complex(float(q))]))
    exact = _exact_coefficients(model, alpha, q)
    for j, (re, im) in enumerate(exact):
        err2 = (re - Fraction(C[0, j].real)) ** 2 + (im - Fraction(C[0, j].imag)) ** 2
        assert err2 <= Fraction(delta[0, j]) ** 2
    seeds = pole_seeds(model, [alpha, alpha], [GaussianRational(q, 0)] * 2)[0]
    assert seeds is not None and seeds.r is not None
    with flint.ctx.workprec(300):
        poly = flint.acb_poly([flint.acb(flint.arb(flint.fmpq(re.numerator, re.denominator)),
                                         flint.arb(flint.fmpq(im.numerator, im.denominator)))
                               for re, im in exact])
        dpoly = poly.derivative()
        for z, r in zip(seeds.z, seeds.r):
            newton = deg * abs(poly(flint.acb(z)) / dpoly(flint.acb(z)))
            assert newton < r and math.isfinite(r) and r < 1e-4 * max(abs(z), 1.0)
    fd = newton_disc_radii(C, delta, seeds.z[None])
    assert disjoint_rows(seeds.z[None], fd.r)[0]
    with flint.ctx.workprec(300):
        for z, lo in zip(seeds.z, fd.d_low[0]):
            assert 0 < lo < abs(dpoly(flint.acb(z)))


def test_float_discs_refuse_overlap_and_bad_input():
    """Discs around two seeds of one root overlap (refused); non-finite coefficients give inf."""
    C = np.array([[2.0, -3.0, 1.0]], dtype=complex)  # (p − 1)(p − 2)
    delta = np.zeros_like(C.real)
    r = newton_disc_radii(C, delta, np.array([[1.0 + 1e-9j, 1.0 - 1e-9j]])).r
    assert not disjoint_rows(np.array([[1.0 + 1e-9j, 1.0 - 1e-9j]]), r)[0]
    good = np.array([[1.0 + 0j, 2.0 + 0j]])
    fd = newton_disc_radii(C, delta, good)
    assert disjoint_rows(good, fd.r)[0] and (fd.r < 1e-12).all()
    assert (fd.d_low > 0.99).all() and (fd.d_low <= 1).all()  # |f'(1)| = |f'(2)| = 1
    bad = newton_disc_radii(np.array([[np.nan, 1.0, 1.0]], dtype=complex), delta, good)
    assert np.isinf(bad.r).all() and (bad.d_low == 0).all()
