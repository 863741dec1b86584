"""core.polyroots: one Horner (ascending, batched), one companion root finder with Newton polish."""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from trackstab_exact.core.polyroots import (companion_roots, continued_roots, derivative_coeffs, horner,
                                            horner_derivs, newton_polish, power_table)

finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)


def _coeffs_from_roots(roots):
    """Ascending coefficients of Π (x − r) (numpy.poly is descending)."""
    return np.poly(roots)[::-1]


@st.composite
def polys_with_roots(draw, min_degree=1, max_degree=8):
    """n distinct complex roots: lattice points 0.5·(a + bi), |a|, |b| ≤ 8, moved by ≤ 0.1
    (so pairwise at least 0.3 apart)."""
    n = draw(st.integers(min_degree, max_degree))
    grid = draw(st.lists(st.tuples(st.integers(-8, 8), st.integers(-8, 8)), min_size=n, max_size=n, unique=True))
    jitter = draw(st.lists(st.tuples(st.floats(-0.1, 0.1), st.floats(-0.1, 0.1)), min_size=n, max_size=n))
    return np.array([complex(0.5 * a + u, 0.5 * b + v) for (a, b), (u, v) in zip(grid, jitter)])


def _match(found, known):
    """Largest distance from a known root to the nearest found root (and back)."""
    d = np.abs(found[:, None] - known[None, :])
    return max(d.min(axis=0).max(), d.min(axis=1).max())


@given(polys_with_roots())
def test_companion_roots_find_known_roots(roots):
    c = _coeffs_from_roots(roots)
    pol = newton_polish(c[None], companion_roots(c[None]), 3)
    assert _match(pol.roots[0], roots) < 1e-8


@given(st.lists(polys_with_roots(min_degree=6, max_degree=6), min_size=2, max_size=5))
def test_batched_equals_one_by_one(root_sets):
    C = np.array([_coeffs_from_roots(r) for r in root_sets])
    batch = newton_polish(C, companion_roots(C), 2).roots
    for i, c in enumerate(C):
        one = newton_polish(c, companion_roots(c), 2).roots
        np.testing.assert_allclose(batch[i], one, rtol=1e-13, atol=1e-13)


@given(st.lists(finite, min_size=1, max_size=10), st.lists(finite, min_size=1, max_size=6))
def test_horner_is_polyval_reversed(c, x):
    c, x = np.array(c), np.array(x)
    ref = np.polyval(c[::-1], x)
    np.testing.assert_allclose(horner(c, x), ref, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(horner(c, x, powers=power_table(x, len(c) - 1)), ref, rtol=1e-10, atol=1e-8)
    d = np.polyder(c[::-1]) if len(c) > 1 else np.zeros(1)
    f, d1, d2 = horner_derivs(c, x, 2)
    np.testing.assert_allclose(f, ref, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(d1, np.polyval(d, x), rtol=1e-11, atol=1e-8)
    np.testing.assert_allclose(d2, np.polyval(np.polyder(d) if len(d) > 1 else [0.0], x), rtol=1e-10, atol=1e-7)


def test_horner_batching_rules():
    rng = np.random.default_rng(1)
    C = rng.normal(size=(5, 4)) + 1j * rng.normal(size=(5, 4))
    x_row = rng.normal(size=5)                 # one point per polynomial
    x_pts = rng.normal(size=(5, 3))            # three points per polynomial
    for i in range(5):
        assert np.isclose(horner(C, x_row)[i], np.polyval(C[i, ::-1], x_row[i]))
        np.testing.assert_allclose(horner(C, x_pts)[i], np.polyval(C[i, ::-1], x_pts[i]))
    np.testing.assert_allclose(horner(C, x_pts, powers=power_table(x_pts, 3)), horner(C, x_pts))
    # derivative pair on the points axis, with and without a power table
    f, d = horner_derivs(C, x_pts)
    fV, dV = horner_derivs(C, x_pts, powers=power_table(x_pts, 3))
    np.testing.assert_allclose(f, fV)
    np.testing.assert_allclose(d, dV)
    np.testing.assert_allclose(d, horner(derivative_coeffs(C), x_pts))


def test_horner_on_exact_and_ball_scalars():
    c = [Fraction(1, 3), Fraction(-2), Fraction(5, 7)]
    x = Fraction(3, 2)
    assert horner(c, x) == c[0] + c[1] * x + c[2] * x * x
    f, d = horner_derivs(c, x)
    assert d == c[1] + 2 * c[2] * x
    assert derivative_coeffs(c) == [c[1], 2 * c[2]]


def test_companion_special_rows():
    C = np.array([[1.0, 2.0, 0.0],            # leading coefficient 0: no roots
                  [1.0, np.inf, 1.0],         # not finite
                  [2.0, -3.0, 1.0]])
    R = companion_roots(C)
    assert np.isnan(R[:2]).all()
    np.testing.assert_allclose(np.sort(R[2].real), [1.0, 2.0])
    np.testing.assert_allclose(companion_roots(np.array([[3.0, -1.5]])), [[2.0]])  # degree 1
    assert companion_roots(np.array([1.0, 0.0, 1.0])).shape == (2,)                # unbatched


def test_newton_modes():
    c = _coeffs_from_roots([1.0, 2.0, -3.0])
    r0 = np.array([[1.01, 1.98, -3.02]])
    fixed = newton_polish(c[None], r0, 3)
    assert fixed.converged is None and fixed.roots.shape == (1, 3)
    stop = newton_polish(c[None], r0, 50, rtol=1e-12)
    assert stop.converged.tolist() == [True]
    np.testing.assert_allclose(np.sort(stop.roots[0].real), [-3.0, 1.0, 2.0], rtol=1e-13)
    assert (stop.step < 1e-10).all()
    # one step only: not converged yet
    assert newton_polish(c[None], r0, 1, rtol=1e-14).converged.tolist() == [False]


def _path(N):
    """Polynomials of degree 5 along a path: roots moving smoothly with t."""
    t = np.linspace(0, 1, N)
    roots = np.stack([1 + t, -2 + 1j * t, 3j - t, 0.5 - 2j + t * t, -4 + 0.3 * t], axis=1)
    return np.array([_coeffs_from_roots(r) for r in roots]), roots


@pytest.mark.parametrize("N", [20, 300])
def test_continued_roots_follow_a_path(N):
    C, roots = _path(N)
    z, step = continued_roots(C, coarse=16)
    for i in range(N):
        assert _match(z[i], roots[i]) < 1e-9
    assert (step <= 1e-7 * np.abs(z)).all()


def test_continued_roots_redo_a_bad_seed():
    C, roots = _path(300)
    C[150] = _coeffs_from_roots([10, -10, 10j, -10j, 7])    # far from its neighbours' roots
    z, _ = continued_roots(C, coarse=16)
    assert _match(z[150], np.array([10, -10, 10j, -10j, 7])) < 1e-9
    assert _match(z[151], roots[151]) < 1e-9
