"""The double-double tier of K (point_kernel_dd): its arithmetic against exact rationals (within
the stated error bounds, plain and compiled), its restated value formulas against the float
ones, its values against ball arithmetic within its stated error, and its place in
flexibility_point (tier 2 where float64 is too weak)."""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from strategies import track_params
import trackstab_exact as ts
from trackstab_exact.core import double_double as dd
from trackstab_exact.equivalent_flexibility import error_formulas as ef
from trackstab_exact.equivalent_flexibility import point_kernel, point_kernel_dd
from trackstab_exact.equivalent_flexibility.float_roots import companion_roots
from trackstab_exact.equivalent_flexibility.model import EPS, model_for
from trackstab_exact.equivalent_flexibility.stack import point_stack, point_stack_dd
from trackstab_exact.equivalent_flexibility.values import FLEXIBILITY_STATS

U2 = 2.0 ** -106


def _dd_number(x, f):
    """A double-double hi + lo with hi = x and |lo| ≤ ulp(x)/2 (f ∈ [-1/2, 1/2])."""
    return x, f * math.ulp(x) if x else 0.0


def _exact(h, l):
    return Fraction(h) + Fraction(l)


reals = st.floats(-1e6, 1e6, allow_nan=False).filter(lambda x: abs(x) > 1e-6)
fracs = st.floats(-0.5, 0.5)


@pytest.mark.parametrize("compiled", [False, True])
@given(reals, fracs, reals, fracs)
@settings(max_examples=200, deadline=None)
def test_real_operations_within_their_bounds(compiled, x, fx, y, fy):
    if compiled:
        point_kernel_dd.compile_steps()  # numba's JIT of the module's functions
    a, b = _dd_number(x, fx), _dd_number(y, fy)
    ops = [(f if compiled else getattr(f, "py_func", f)) for f in (dd.dd_add, dd.dd_mul, dd.dd_div)]
    A, B = _exact(*a), _exact(*b)
    for op, exact, bound in zip(ops, (A + B, A * B, A / B), (3 * U2 + 13 * 2.0 ** -159, 7 * U2, 16 * U2)):
        h, l = op(a[0], a[1], b[0], b[1])
        assert abs(l) <= math.ulp(h)  # normalized
        if exact:
            assert abs((_exact(h, l) - exact) / exact) <= bound


@given(reals, fracs, reals, fracs, reals, fracs, reals, fracs)
@settings(max_examples=150, deadline=None)
def test_complex_operations_within_eps_dd(a0, a1, a2, a3, b0, b1, b2, b3):
    """|error| ≤ EPS_DD·|a||b| (product) and EPS_DD·|a|/|b| (quotient): the unit roundoff the
    tier's error formulas use."""
    a = _dd_number(a0, a1) + _dd_number(a2, a3)
    b = _dd_number(b0, b1) + _dd_number(b2, b3)
    A = (_exact(a[0], a[1]), _exact(a[2], a[3]))
    B = (_exact(b0, b[1]), _exact(b2, b[3]))
    P = (A[0] * B[0] - A[1] * B[1], A[0] * B[1] + A[1] * B[0])
    nB2 = B[0] ** 2 + B[1] ** 2
    Q = ((A[0] * B[0] + A[1] * B[1]) / nB2, (A[1] * B[0] - A[0] * B[1]) / nB2)
    absA, absB = math.hypot(float(A[0]), float(A[1])), math.sqrt(float(nB2))
    for op, exact, size in ((dd.c_mul, P, absA * absB), (dd.c_div, Q, absA / absB)):
        r = op(a, b)
        err = math.hypot(float(_exact(r[0], r[1]) - exact[0]), float(_exact(r[2], r[3]) - exact[1]))
        assert err <= dd.EPS_DD * size


cplx = st.complex_numbers(min_magnitude=1e-3, max_magnitude=1e3, allow_nan=False, allow_infinity=False)


@given(cplx, cplx, cplx, cplx, cplx, cplx, cplx)
@settings(max_examples=100, deadline=None)
def test_restated_formulas_match_float_ones(Np, N1, N0, D1, D2, dDv, Dp):
    """One formula, two arithmetics: the double-double derivative residue rounds to the float
    formula's value (within the float formula's own rounding, relative to the size of its parts)."""
    point_kernel_dd.compile_steps()
    dp, g = point_kernel_dd.derivative_residue_dd(*(dd.c_of(z) for z in (Np, N1, N0, D1, D2, dDv, Dp)))
    dpf = ef.pole_shift(Dp, D1)
    gf = ef.derivative_residue(Np, N1, N0, D1, D2, dDv, dpf)
    size = ef.derivative_residue_size(Np, N1, N0, D1, D2, dDv, dpf)
    assert abs(dd.c_value(dp) - dpf) <= 8 * EPS * abs(dpf)
    assert abs(dd.c_value(g) - gf) <= 64 * EPS * size


def _tiers(P, alpha, q):
    m = model_for(P)
    f64 = point_kernel.point_float64(point_stack(m), alpha, complex(q), None, EPS, True,
                                     lambda c: companion_roots(c[None, :])[0])
    if f64 is None or not np.isfinite(f64[4]).all():
        return f64, None
    return f64, point_kernel_dd.point_dd(point_stack_dd(m), alpha, complex(q), f64[4], True)


def _check_against_balls(P, alpha, q, vals, rel):
    ref = ts.flexibility(P, Fraction(alpha), Fraction(q), digits=40, derivative="both")
    for x, b in zip(vals, ref):
        exact = complex(b.mid())
        assert abs(x - exact) <= 2 * rel * abs(exact) + 1e-300


@pytest.mark.skipif(not point_kernel.AVAILABLE, reason="numba not available")
@given(track_params(damping=(1e-10, 1e-1), allow_buckled=False), st.floats(0.05, 5),
       st.floats(1e-4, 5))
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_tier_against_balls(P, alpha, q):
    """Where the tier answers (finite estimate), each of K, ∂K/∂q, ∂K/∂α is within its stated
    error of 40-digit balls; its estimate is never weaker than the float64 one's by more than
    the final roundings (to float64, times ±2πi)."""
    f64, d = _tiers(P, alpha, q)
    if d is None:
        return
    S, Gq, Ga, rel, _R = d
    if math.isfinite(rel):
        _check_against_balls(P, alpha, q, [2j * np.pi * x for x in (S, Gq, Ga)], rel)
        assert rel <= max(f64[3], 1e-300) + 4 * EPS or not math.isfinite(f64[3])


@pytest.mark.skipif(not point_kernel.AVAILABLE, reason="numba not available")
@pytest.mark.parametrize("case, eta, alpha, q", [
    ("case1", "1e-10", 0.1546, 0.005968679),   # next to a singular frequency
    ("case4", "1e-10", 0.4470912778, 0.00676553),   # float64 estimate ~5e-4 (a trace point)
    ("case4", "1e-10", 0.4562231468, 1e-12),        # next to q = 0
])
def test_tier_decides_where_float64_cannot(case, eta, alpha, q):
    P = ts.TrackParams.preset(case).with_damping(eta)
    f64, d = _tiers(P, alpha, q)
    assert d is not None and d[3] < 1e-14 and d[3] < 1e-3 * f64[3]
    _check_against_balls(P, alpha, q, [2j * np.pi * x for x in d[:3]], d[3])
    FLEXIBILITY_STATS.reset()
    v = ts.flexibility_point(P, alpha, q, rtol=1e-12)
    assert v.tier == 2 and FLEXIBILITY_STATS.double_double_points == 1
    assert abs(v.K - 2j * np.pi * d[0]) <= 1e-15 * abs(v.K)
