"""The sums of the semi-analytical series (Eq. 120): a uniform τ grid goes through the chirp-z
transform, other τ through the direct sums — the same series within the rounding bound the result
states (``error_rounding``), the direct one bit for bit the matrix product of cos and sin; and the
factor e^{aτ} of Eq. 120, which amplifies the truncated tail and the rounding at large aτ, is in
the stated errors (a series off by orders of magnitude is not reported as accurate)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from reference_values import CASE3_STABILITY, FIG21
import trackstab_exact as ts
from trackstab_exact import AccuracyWarning, TrackParams

CASE3 = TrackParams.preset("case3").with_damping(CASE3_STABILITY["damping"])
A3 = FIG21["alpha"]
EM = CASE3_STABILITY["eta_M"]
QUAD = ("1e-3", "2.5", "2e-4")


def test_grid_and_direct_routes_agree_within_the_stated_rounding():
    taus = np.arange(0.0, 501, 5.0)
    grid = ts.sam_time_series(CASE3, A3, EM, taus, *QUAD)              # uniform: chirp-z
    odd = np.concatenate([taus, [2.5]])                                # not uniform: direct
    direct = ts.sam_time_series(CASE3, A3, EM, odd, *QUAD)
    assert grid.ok and direct.ok
    assert 0 < grid.error_rounding < 1e-9 and 0 < direct.error_rounding < 1e-9
    tol = (grid.error_rounding + direct.error_rounding) * grid.w_scale
    assert np.max(np.abs(grid - direct[:-1])) <= tol
    # the direct sums are the matrix products of cos and sin of the phases, bit for bit
    a, dq = 1e-3, 2e-4
    qr = np.arange(12501) * dq
    wts = np.full(qr.size, dq)
    wts[0] = wts[-1] = dq / 2
    W = ts.sam_transform(CASE3, A3, EM, qr - 1j * a)
    ph = np.outer(odd, qr)
    ref = (np.cos(ph) @ (W.real * wts) - np.sin(ph) @ (W.imag * wts)) * (np.exp(a * odd) / np.pi)
    assert np.array_equal(direct.values, ref)


def test_grid_route_in_any_order_and_with_repeats():
    taus = np.arange(0.0, 301, 3.0)
    base = ts.sam_time_series(CASE3, A3, EM, taus, *QUAD)
    perm = np.random.default_rng(3).permutation(taus.size)
    mixed = np.concatenate([taus[perm], [0.0, 150.0]])
    other = ts.sam_time_series(CASE3, A3, EM, mixed, *QUAD)
    assert np.array_equal(other[:-2], base.values[perm])
    assert other[-2] == base[0] and other[-1] == base[50]


def test_large_a_tau_is_not_reported_accurate():
    """a = 1e-2 up to τ = 5000 (e^{aτ} = e^50) meets the alias and period conditions, but the
    truncated tail is multiplied by e^{aτ}: the series is wrong by ~1e14 of its size, and the
    result says so; at a = 3e-3 the amplified tail is ~1 % (stated: 5 %), and a longer q_max
    brings it within rtol, as the stated error says."""
    taus = np.arange(0.0, 5001, 100.0)
    ref = ts.sam_time_series(CASE3, A3, EM, taus, FIG21["a"], FIG21["q_max"], FIG21["dq"])
    assert ref.ok
    with pytest.warns(AccuracyWarning, match="amplified by e\\^\\(aτ\\)"):
        bad = ts.sam_time_series(CASE3, A3, EM, taus, "1e-2", "2.5", "1e-3")
    assert not bad.ok and bad.error_alias < 1e-20 and bad.error_truncation > 0.1
    assert np.max(np.abs(bad - ref)) > 1e6 * ref.w_scale                  # the series is wrong
    with pytest.warns(AccuracyWarning, match="q_max"):
        mid = ts.sam_time_series(CASE3, A3, EM, taus, "3e-3", "2.5", "5e-4")
    err = np.max(np.abs(mid - ref)) / ref.w_scale
    assert 1e-3 < err <= mid.error_truncation                            # measured 1 %, stated 5 %
    with warnings.catch_warnings():
        warnings.simplefilter("error", AccuracyWarning)
        good = ts.sam_time_series(CASE3, A3, EM, taus, "3e-3", str(mid.q_max_needed * 1.2), "5e-4")
    assert good.ok and np.max(np.abs(good - ref)) / ref.w_scale < 1e-3


def test_tail_amplification():
    from trackstab_exact.timeseries import tail_amplification

    assert tail_amplification(1e-4, 2.5, 0.0) == 1.0
    assert tail_amplification(0.0, 2.5, 1e6) == 1.0
    # at large aτ the end of the range wins, with the 4/(τ q_max) of the integration by parts
    assert tail_amplification(1e-2, 2.5, 5000.0) == pytest.approx(np.exp(50.0) * 4 / (5000 * 2.5), rel=1e-12)
    taus = np.linspace(0.0, 3000.0, 300_001)
    for a in (1e-4, 1e-3, 3e-3):
        dense = np.max(np.exp(a * taus) * np.minimum(1.0, 4 / (np.maximum(taus, 1e-300) * 2.5)))
        assert tail_amplification(a, 2.5, 3000.0) == pytest.approx(dense, rel=1e-6)
