"""The slice scan's Hermite bound on the scale of Im K: it finds every zero the bound on the scale
of K finds (the bound it never exceeds), also where three zeros lie within 5e-7 of each other in
the core of a crossing of singular frequencies, and it does not split intervals where Im K is a
smooth fraction η of K."""

from __future__ import annotations

import importlib
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import trackstab_exact as ts

scan = importlib.import_module("trackstab_exact.instability.scan")

CASE1 = ts.TrackParams.preset("case1").with_damping("1e-10")
CASE2 = ts.TrackParams.preset("case2").with_damping("1e-10")
CASE4 = ts.TrackParams.preset("case4").with_damping("1e-8")
CROSSING = 0.151650023  # two singular frequencies of Case 1 cross here (core ≈ 1e-12 wide at 1e-10)


def _zeros(params, alpha):
    s = scan.scan_slice(params, alpha)
    return s, scan.refine_roots(params, float(alpha), s)


def _same_zeros(a, b):
    return a.shape == b.shape and np.allclose(a, b, rtol=1e-9, atol=0)


@settings(max_examples=8, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(params=st.sampled_from([CASE1, CASE2, CASE4]), k=st.integers(0, 10 ** 6))
def test_the_scale_of_im_k_finds_the_zeros_the_scale_of_k_finds(monkeypatch, params, k):
    alpha = Fraction(5, 100) + Fraction(95, 100) * Fraction(k, 10 ** 6)
    s1, z1 = _zeros(params, alpha)
    with monkeypatch.context() as m:
        m.setattr(scan, "IM_SCALE_FACTOR", math.inf)  # the bound on the scale of K alone
        s2, z2 = _zeros(params, alpha)
    assert _same_zeros(z1, z2)
    assert s1.samples.q.size <= s2.samples.q.size


@pytest.mark.parametrize("offset", [-1e-10, 1e-10, 3.2e-9, 1e-7])
def test_close_zeros_in_the_core_of_a_crossing_are_found(monkeypatch, offset):
    alpha = Fraction(CROSSING + offset)
    _s, z = _zeros(CASE1, alpha)
    with monkeypatch.context() as m:
        m.setattr(scan, "IM_SCALE_FACTOR", math.inf)
        _s2, z2 = _zeros(CASE1, alpha)
    assert _same_zeros(z, z2)
    assert len(z) == (1 if offset < 0 else 3)
    if offset > 0:  # three zeros within 5e-7 (q ≈ 1.2e-3): resolved, not merged
        assert np.all(np.diff(z) > 0) and (z[-1] - z[0]) < 5e-7


def test_the_bound_never_exceeds_the_bound_on_the_scale_of_k(monkeypatch):
    alpha = Fraction(1, 20)
    s = scan.scan_slice(CASE1, alpha)
    b1, m1 = scan._interval_bounds(s.samples, s.bps, 0.15)
    monkeypatch.setattr(scan, "IM_SCALE_FACTOR", math.inf)
    b2, m2 = scan._interval_bounds(s.samples, s.bps, 0.15)
    assert np.all(b1 <= b2) and np.array_equal(m1, m2)
    K = s.samples.K
    small = np.abs(K.imag) < 1e-6 * np.abs(K)
    where = small[:-1] & small[1:]  # intervals where Im K is below 1e-6 of K at both ends
    where[0] = False  # (the interval at q = 0 keeps the scale of K)
    ratio = b1[where] / b2[where]
    assert where.sum() > 100 and np.median(ratio) < 1e-4 and ratio.max() < 1e-2


def test_no_splitting_where_im_k_is_a_smooth_fraction_of_k():
    """Case 1 at damping 1e-10, α = 0.05: Im K is 1e-10 of K over most of q; the refinement
    adds under half the grid's samples (on the scale of K it added four times the grid)."""
    alpha = Fraction(1, 20)
    bps = np.array(scan.branch_points_cached(CASE1, alpha), dtype=complex)
    grid = scan._scan_grid(bps, scan.q_max(bps), 0.15)
    s = scan.scan_slice(CASE1, alpha)
    assert s.samples.q.size < 1.5 * grid.size
