"""Newton for the branch points (d3 = ∂d3/∂p = 0 in (p, q)): compiled and as plain Python (one
source), the residual of the system at the solution in high precision, dq_b/dα against a central
difference of q_b(α)."""

from __future__ import annotations

from fractions import Fraction
import importlib
import types

import mpmath

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from strategies import track_params
from trackstab_exact import TrackParams
from trackstab_exact.core import jit
from trackstab_exact.instability import bp_newton as bn

bpm = importlib.import_module("trackstab_exact.instability.branch_points")


def _starts(P, alpha):
    """The undamped discriminant zeros near the positive axis and their double roots p."""
    q0 = np.array(bpm._undamped_disc_roots(P, Fraction(alpha)), dtype=complex)
    q0 = q0[(q0.real > 0) & (np.abs(q0.imag) < 0.5 * np.abs(q0))]
    return bpm._double_root_ps(P, alpha, q0) if q0.size else q0, q0


def _residual(T, alpha, p, q):
    """|d3|, |∂p d3| at (p, q) on the table, relative to Σ|c_k||p|^k, in 40 digits."""
    with mpmath.workdps(40):
        p, q, a = mpmath.mpc(p), mpmath.mpc(q), mpmath.mpf(alpha)
        c = [sum(mpmath.mpc(T[k, i, j]) * q ** i * a ** j for i in range(T.shape[1])
                 for j in range(T.shape[2])) for k in range(T.shape[0])]
        f = sum(ck * p ** k for k, ck in enumerate(c))
        fp = sum(k * ck * p ** (k - 1) for k, ck in enumerate(c) if k)
        scale = sum(abs(ck) * abs(p) ** k for k, ck in enumerate(c))
        return float(abs(f) / scale), float(abs(fp) * (abs(p) + 1) / scale)


def _central(T, alpha, p, q, dq, h):
    """(q_b(α + h) − q_b(α − h)) / 2h by Newton from the first-order predictions (None if one fails)."""
    _pa, qa, oka, _ = bn.bp_newton(T, alpha + h, [p], [q + dq * h])
    _pb, qb, okb, _ = bn.bp_newton(T, alpha - h, [p], [q - dq * h])
    return (qa[0] - qb[0]) / (2 * h) if oka[0] and okb[0] else None


#: a near-double branch point (q ≈ 1.858 twice) where the two arithmetics' "converged" differ,
#: and (ηs = 70, damping 1e-10) pairs of branch points 1e-8 |q| apart near q ≈ 58, 64, 76
_NEAR_DOUBLE = TrackParams(1, 2, Fraction(3, 100), Fraction(1, 25), 0, 0, Fraction(1, 10 ** 10),
                           Fraction(1, 10), Fraction(1, 10 ** 10))
_NEAR_PAIRS = TrackParams(1, 2, Fraction(3, 100), Fraction(1, 25), 70, 0, Fraction(1, 10 ** 10),
                          Fraction(1, 10 ** 10), Fraction(1, 10 ** 10))


@given(track_params(damping=(1e-10, 1e-1), allow_buckled=False), st.floats(0.05, 2.0))
@example(_NEAR_DOUBLE, 1.0)
@example(_NEAR_PAIRS, 0.5)
@example(_NEAR_PAIRS, 1.0)
@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_branch_point_newton(P, alpha):
    p0, q0 = _starts(P, alpha)
    if not q0.size:
        return
    T = bpm.d3_table(P)
    p, q, ok, dq = bn.bp_newton(T, alpha, p0, q0)
    plain = np.zeros(p0.size, bool), np.zeros(p0.size, complex)
    pp, qq = p0.astype(complex).copy(), q0.astype(complex).copy()
    bn._newton(T, float(alpha), pp, qq, 30, 1e-12, bn.EPS64, *plain)  # run by Python
    # the same iterates to rounding — except next to two branch points closer than ~1e-7 |q|
    # (damping 1e-10): there Python's complex division and abs (not numba's) can take a start to
    # the other one of the pair, or leave "converged" on the other side of its threshold.  So:
    # every converged iterate of either run solves the system (40 digits), and where both
    # converged they are the same root or two such solutions within 1e-6 |q|
    for k in np.nonzero(ok)[0]:
        r0, r1 = _residual(T, alpha, p[k], q[k])
        assert r0 < 1e-12 and r1 < 1e-9
    for k in np.nonzero(plain[0])[0]:
        r0, r1 = _residual(T, alpha, pp[k], qq[k])
        assert r0 < 1e-12 and r1 < 1e-9
    both = plain[0] & ok
    assert np.allclose(qq[both], q[both], rtol=1e-6, atol=0)
    same = np.abs(qq - q) <= 1e-11 * np.abs(q)
    assert same[both].sum() >= 0.5 * both.sum()  # a near pair is the exception
    for k in np.nonzero(ok)[0]:
        if abs(q[k].imag) > 1e-3 * abs(q[k]):
            h = 1e-4 * alpha
            d1, d2 = _central(T, alpha, p[k], q[k], dq[k], h), _central(T, alpha, p[k], q[k], dq[k], h / 2)
            if d1 is not None and d2 is not None:
                fd = (4 * d2 - d1) / 3  # Richardson: O(h⁴), plus Newton's 1e-12 |q| over h
                assert abs(fd - dq[k]) <= 1e-6 * abs(dq[k]) + 1e-10 * abs(q[k]) / h


@pytest.mark.skipif(not jit.AVAILABLE, reason="numba not available")
def test_kernel_is_compiled():
    k = bn._kernel()  # the ahead-of-time export or numba's dispatcher, never the Python function
    assert k is not bn._newton and not isinstance(k, types.FunctionType)
