"""Trigonometric sums on a uniform frequency grid (trackstab_exact.core.fourier_sums): the chirp-z
transform and the direct sums agree within their rounding bounds, each bound holds against sums
in 30-digit arithmetic, the bounds are tight enough to mean something, and uniform τ grids are
recognised (only those)."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from trackstab_exact.core.fourier_sums import chirp_sums, direct_sums, fft_length, uniform_grid


def _coefficients(n, seed, decay):
    rng = np.random.default_rng(seed)
    return (rng.standard_normal(n) + 1j * rng.standard_normal(n)) * np.exp(-decay * np.arange(n) / n)


@settings(max_examples=40, deadline=None)
@given(n=st.integers(2, 600), m=st.integers(1, 400), seed=st.integers(0, 2**32 - 1),
       dq=st.floats(1e-5, 0.5), h=st.floats(1e-3, 20.0), t0=st.one_of(st.just(0.0), st.floats(0.0, 1e3)),
       decay=st.floats(0.0, 8.0))
def test_chirp_equals_direct_within_the_bounds(n, m, seed, dq, h, t0, decay):
    c = _coefficients(n, seed, decay)
    t = t0 + np.arange(m) * h
    s1, e1 = direct_sums(c, dq, t)
    s2, e2 = chirp_sums(c, dq, t0, h, m)
    assert np.max(np.abs(s1 - s2)) <= e1 + e2
    r, e3 = direct_sums(c, dq, t, chunk=7, real=True)           # blocks and the real part
    assert e3 == e1 and np.max(np.abs(r - s1.real)) <= 2 * e1
    assert e2 <= 1e-9 * np.sum(np.abs(c))                        # a bound that means something


@pytest.mark.parametrize("t0", [0.0, 37.25])
def test_each_bound_holds_against_30_digit_sums(t0):
    """The Fig. 21b shape in small: nodes k·dq, τ = t0 + 5j; the reference sums the same float
    coefficients with the exact phases k·dq·τ in 30 digits."""
    n, m, dq, h = 3000, 200, 5e-4, 5.0
    c = _coefficients(n, 7, 3.0) / np.arange(1, n + 1)
    t = t0 + np.arange(m) * h
    s1, e1 = direct_sums(c, dq, t)
    s2, e2 = chirp_sums(c, dq, t0, h, m)
    with mpmath.workdps(30):
        dqm = mpmath.mpf(dq)
        cm = [mpmath.mpc(float(x.real), float(x.imag)) for x in c]
        for j in (0, 1, 77, m - 1):
            tau = mpmath.mpf(t0) + j * mpmath.mpf(h)
            exact = complex(mpmath.fsum(cm[k] * mpmath.expj(k * dqm * tau) for k in range(n)))
            assert abs(exact - s1[j]) <= e1
            assert abs(exact - s2[j]) <= e2
    assert e2 < 1e-11 * np.sum(np.abs(c)) and e1 < 1e-11 * np.sum(np.abs(c))


def test_fft_length_is_the_smallest_5_smooth_length():
    def smooth(x):
        for p in (2, 3, 5):
            while x % p == 0:
                x //= p
        return x == 1

    for n in list(range(1, 400)) + [51001, 65537, 100_001]:
        L = fft_length(n)
        assert L >= n and smooth(L)
        assert not any(smooth(k) for k in range(n, L))


def test_uniform_grids_are_recognised():
    t = np.arange(0.0, 5001, 5.0)
    t0, h, m, j, dev = uniform_grid(t)
    assert (t0, h, m, dev) == (0.0, 5.0, 1001, 0.0) and np.array_equal(j, np.arange(1001))
    # any order, duplicates, any shape: the index maps each entry to its grid point
    rng = np.random.default_rng(1)
    u = np.concatenate([[0.0], np.linspace(0.0, 1.0, 101)])[rng.permutation(102)].reshape(6, 17)
    t0, h, m, j, dev = uniform_grid(u)
    assert m == 101 and dev <= 1e-15 and np.count_nonzero(j == 0) == 2
    assert np.max(np.abs(t0 + j * h - u.ravel())) <= dev
    assert uniform_grid(np.arange(10.0)) is None                      # too few values
    assert uniform_grid(np.delete(np.arange(100.0), 50)) is None      # a gap
    bent = np.arange(100.0)
    bent[40] += 1e-9
    assert uniform_grid(bent) is None                                 # not uniform to a few ulps
