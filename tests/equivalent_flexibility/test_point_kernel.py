"""The compiled float64 single-point tier (point_kernel) against the numpy path it compiles
(_point_terms + float_sums): same values to rounding, same error estimates, same poles, same
refusals; and the shared error formulas on arrays and scalars."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from strategies import track_params
import trackstab_exact as ts
from trackstab_exact.equivalent_flexibility import error_formulas as ef
from trackstab_exact.equivalent_flexibility import point_kernel
from trackstab_exact.equivalent_flexibility.float_batch import float_sums
from trackstab_exact.equivalent_flexibility.float_roots import companion_roots
from trackstab_exact.equivalent_flexibility.model import EPS, model_for
from trackstab_exact.equivalent_flexibility.point import _point_terms, point_stack

pytestmark = pytest.mark.skipif(not point_kernel.AVAILABLE, reason="numba not available")


def _both(P, alpha, q, seeds=None):
    m = model_for(P)
    T = _point_terms(m, alpha, complex(q), seeds)
    k = point_kernel.point_float64(point_stack(m), alpha, complex(q), seeds, EPS, True,
                                   lambda c: companion_roots(c[None, :])[0])
    return T, k


def _against_balls(P, alpha, q, vals, rel):
    """Each value within twice its stated relative error of ball arithmetic."""
    from fractions import Fraction
    ref = ts.flexibility(P, Fraction(alpha), Fraction(q), digits=25, derivative="both")
    for x, b in zip(vals, ref):
        exact = complex(b.mid())
        assert abs(x - exact) <= 2 * rel * abs(exact) + 1e-300


def _agree(T, k, P, alpha, q):
    """The kernel and the numpy point path: the same refusals, the same poles to within their
    error bounds, values within their stated errors of each other; where only one of them
    decides every pole (a margin or a separation at the threshold, which the rounding of the
    two evaluation orders can put on either side), that one within its error of the balls."""
    assert (T is None) == (k is None)
    if T is None:
        return
    S, rel, _m, _c, ex = float_sums(T, True)
    kS, kGq, kGa, krel, kR = k
    R = T["p"][0]
    assert np.all(np.abs(kR - R) <= 2 * T["err"][0] + 1e-13 * np.abs(R).max())
    numpy_vals = (2j * np.pi * S[0], 2j * np.pi * ex[0][0], 2j * np.pi * ex[1][0])
    kernel_vals = (2j * np.pi * kS, 2j * np.pi * kGq, 2j * np.pi * kGa)
    if math.isfinite(rel[0]) and math.isfinite(krel):
        for a, b in zip(kernel_vals, numpy_vals):
            assert abs(a - b) <= 2 * max(rel[0], krel) * abs(b) + 1e-300
    elif math.isfinite(krel) and krel < 1e-3:
        _against_balls(P, alpha, q, kernel_vals, krel)
    elif math.isfinite(rel[0]) and rel[0] < 1e-3:
        _against_balls(P, alpha, q, numpy_vals, rel[0])


@given(track_params(damping=(1e-10, 1e-1), allow_buckled=False), st.floats(0.05, 5),
       st.floats(1e-4, 5))
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_kernel_matches_numpy_point_path(P, alpha, q):
    """Unseeded (companion eigenvalues) and seeded by the numpy path's poles."""
    T, k = _both(P, alpha, q)
    _agree(T, k, P, alpha, q)
    if T is not None and np.isfinite(T["p"]).all():
        T2, k2 = _both(P, alpha, q, seeds=T["p"][0])
        _agree(T2, k2, P, alpha, q)


@pytest.mark.parametrize("case, eta, alpha, q", [
    ("case1", "1e-10", 0.1546, 0.005968679),   # next to a singular frequency: float64 too weak
    ("case4", "1e-6", 0.4517, 0.05),
    ("case3", "1e-4", 0.3, 1.7),
])
def test_kernel_matches_numpy_at_paper_points(case, eta, alpha, q):
    P = ts.TrackParams.preset(case).with_damping(eta)
    _agree(*_both(P, alpha, q), P, alpha, q)


def test_flexibility_point_uses_kernel_and_matches_balls():
    """flexibility_point's tier 1 (compiled) agrees with ball arithmetic to its stated bound."""
    from fractions import Fraction
    P = ts.TrackParams.preset("case4").with_damping("1e-6")
    v = ts.flexibility_point(P, 0.4517, 0.05)
    assert v.tier == 1 and v.rel_error < 1e-10
    ref = ts.flexibility(P, Fraction(0.4517), Fraction(0.05), digits=20, derivative="both")
    for x, b in zip((v.K, v.Kq, v.Ka), ref):
        assert abs(x - complex(b.mid())) <= 2 * v.rel_error * abs(complex(b.mid()))


@given(st.complex_numbers(min_magnitude=1e-3, max_magnitude=1e3),
       st.complex_numbers(min_magnitude=1e-3, max_magnitude=1e3),
       st.floats(1e-3, 1e3))
def test_error_formulas_same_on_arrays_and_scalars(f, D1, scale):
    """One source: the formulas give the same numbers (to the rounding of |z|, which numpy and
    Python compute differently) elementwise on arrays, on scalars and compiled."""
    a = ef.root_error_bound(np.array([f, f]), np.array([D1, D1]), np.array([scale, scale]), 8, EPS)
    b = ef.root_error_bound(f, D1, scale, 8, EPS)
    point_kernel.compile_steps()
    c = point_kernel._root_error_bound(f, D1, scale, 8, EPS)
    assert a[0] == a[1] and abs(a[0] - b) <= 4 * EPS * b and abs(c - b) <= 4 * EPS * b
    r = ef.residue_error(np.array([D1]), np.array([scale]), np.array([f]), np.array([D1]),
                         np.array([scale]), np.array([scale]), 1.0, 8, EPS)
    s = ef.residue_error(D1, scale, f, D1, scale, scale, 1.0, 8, EPS)
    assert abs(r[0] - s) <= 8 * EPS * s


# ----------------------------------------------------------------------------- rows at one α
def _float_mode(P, alpha, q, derivative, jit):
    """flexibility's float mode with the compiled rows on or off (the numpy tier 1)."""
    saved = point_kernel.AVAILABLE
    point_kernel.AVAILABLE = jit
    try:
        return ts.flexibility(P, alpha, q, derivative=derivative, rtol=1e-6, return_info=True)
    finally:
        point_kernel.AVAILABLE = saved


@given(track_params(damping=(1e-10, 1e-1), allow_buckled=False), st.floats(0.05, 3),
       st.sampled_from([False, True, "both"]))
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_compiled_rows_match_numpy_float_mode(P, alpha, derivative):
    """A slice of 400 real q at one α (the scans' use): compiled rows and the numpy tiers give
    the same values to within their stated errors, comparable estimates and the same tiers."""
    q = np.linspace(0, 4, 401)[1:]
    a, ia = _float_mode(P, alpha, q, derivative, True)
    b, ib = _float_mode(P, alpha, q, derivative, False)
    a = a if isinstance(a, tuple) else (a,)
    b = b if isinstance(b, tuple) else (b,)
    tol = 2 * np.maximum(ia.rel_error, ib.rel_error) + 1e-14
    for x, y in zip(a, b):
        assert np.all(np.abs(x - y) <= tol * np.abs(y) + 1e-300)
    both = np.isfinite(ia.rel_error_float64) & np.isfinite(ib.rel_error_float64)
    ratio = ia.rel_error_float64[both] / ib.rel_error_float64[both]
    assert np.median(ratio) < 2 and np.median(ratio) > 0.5
    assert np.mean(ia.tier == ib.tier) > 0.9


def test_compiled_rows_second_basis_and_stats():
    """Case 4 at damping 1e-10: rows whose poles cluster near p = q/α need the second basis (as
    in the numpy path); the compiled rows count as compiled points, match the numpy tiers, and
    are within the error they state of ball arithmetic at a few of those rows."""
    from fractions import Fraction
    from trackstab_exact.equivalent_flexibility import FLEXIBILITY_STATS
    P = ts.TrackParams.preset("case4").with_damping("1e-10")
    q = np.linspace(0, 2, 401)[1:]
    FLEXIBILITY_STATS.reset()
    (K, Kq), info = _float_mode(P, 0.4517, q, True, True)
    assert FLEXIBILITY_STATS.compiled_points == 400 and FLEXIBILITY_STATS.shifted_points > 100
    (K0, Kq0), info0 = _float_mode(P, 0.4517, q, True, False)
    tol = 2 * np.maximum(info.rel_error, info0.rel_error) + 1e-14
    assert np.all(np.abs(K - K0) <= tol * np.abs(K0)) and np.all(np.abs(Kq - Kq0) <= tol * np.abs(Kq0))
    assert np.all(info.rel_error <= 1e-6)
    for i in (150, 250, 399):
        ref = ts.flexibility(P, Fraction(0.4517), Fraction(q[i]), digits=20)
        assert abs(K[i] - complex(ref.mid())) <= 2 * info.rel_error[i] * abs(complex(ref.mid()))
