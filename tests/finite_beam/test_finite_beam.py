"""Tests of trackstab_exact.finite_beam: modes, orthogonality, closed-form modal response,
and the long-beam validation of the infinite-beam steady state (Sec. 3.4)."""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from strategies import track_params
from trackstab_exact import TrackParams
from trackstab_exact import polynomials as gen
from trackstab_exact.finite_beam import (
    _duhamel,
    finite_beam_field,
    finite_beam_modes,
    finite_beam_response,
)
from trackstab_exact.resonance import critical_velocities
from trackstab_exact.steady import steady_deflection

CASE1 = TrackParams.preset("case1")
CASE2 = TrackParams.preset("case2")


@settings(max_examples=20)
@given(track_params(damping=None))
def test_modes_solve_the_cubic_and_are_orthogonal(P):
    try:
        m = finite_beam_modes(P, 50, p_max=6)
    except ValueError as e:  # beyond the buckling limit of ηN
        assert "buckling" in str(e)
        return
    assert np.allclose(m.p, m.n * math.pi / 50)
    e = [np.broadcast_to(np.asarray(c, float), m.p.shape)[:, None]
         for c in gen.modal_cubic(m.p, *P.as_tuple(float))]
    lam = m.omega ** 2
    res = sum(c * lam ** k for k, c in enumerate(e))
    scale = sum(np.abs(c) * lam ** k for k, c in enumerate(e))
    assert np.all(np.abs(res) <= 1e-9 * scale)
    m_err, k_err = m.orthogonality_error()
    assert m_err < 1e-9 and k_err < 1e-8
    assert np.all(np.diff(m.omega, axis=1) > 0)


def test_modes_match_symmetric_eigensolver():
    P = TrackParams.preset("track").undamped_copy()
    m = finite_beam_modes(P, 30, n_modes=12)
    Mh = np.diag([1.0, float(P.mu_s), float(P.mu_b)]) ** 0.5
    for i, p in enumerate(m.p):
        S = np.array(gen.S(p, *P.as_tuple(float)), dtype=float)
        S[0] /= 4
        A = np.linalg.inv(Mh) @ S @ np.linalg.inv(Mh)
        w, v = np.linalg.eigh(A)
        assert np.sqrt(w) == pytest.approx(m.omega[i], rel=1e-12)
        for k in range(3):
            phi = np.linalg.inv(Mh) @ v[:, k]
            phi *= np.sign(phi[0])
            assert phi == pytest.approx(m.shapes[i, k], abs=1e-10)


@pytest.mark.parametrize("omega,Omega,theta,tau", [
    (1.3, 0.7, 0.4, 5.0), (2.0, 2.0, 1.1, 7.5), (0.9, 0.9 + 1e-9, 0.0, 30.0), (3.0, 0.1, 2.0, 0.3)])
def test_duhamel_closed_form(omega, Omega, theta, tau):
    ref = mpmath.quad(lambda s: mpmath.sin(omega * (tau - s)) * mpmath.sin(Omega * s + theta),
                      [0, tau / 2, tau]) / omega
    assert _duhamel(omega, Omega, theta, tau) == pytest.approx(float(ref), rel=1e-10, abs=1e-13)


def test_static_limit_springs_in_series():
    """Very slow load in the middle of a long beam: κ_eff^(−3/4) (infinite-beam static value)."""
    P = CASE2
    m = finite_beam_modes(P, 200, p_max=30)
    r = finite_beam_response(P, 1e-3, modes=m, x0=99.9, tau=np.linspace(50, 200, 31))
    # quasi-static plus the free vibration excited by the sudden start (amplitude = static)
    assert r.w.mean() == pytest.approx(float(P.kappa_eff) ** -0.75, rel=0.05)
    assert steady_deflection(P, 1e-3, 0) == pytest.approx(float(P.kappa_eff) ** -0.75, rel=1e-4)


@pytest.mark.parametrize("alpha", [0.1, 0.3, 1.0])
def test_long_beam_approaches_infinite_steady_state(alpha):
    """The moving-point deflection oscillates about the infinite-beam w̃(0) (transient decays)."""
    L = 400
    m = finite_beam_modes(CASE2, L, p_max=25)
    r = finite_beam_response(CASE2, alpha, modes=m, x0=50, n_tau=801)
    ss = steady_deflection(CASE2, alpha, 0.0)
    late = (r.position > 200) & (r.position < 350)
    early = (r.position > 60) & (r.position < 110)
    assert r.w[late].mean() == pytest.approx(ss, rel=2e-3)
    assert np.ptp(r.w[late]) < np.ptp(r.w[early])


def test_deflection_shape_around_the_load():
    """Away from the start, the finite-beam shape near the load is the steady shape."""
    L, a = 400, 0.3
    m = finite_beam_modes(CASE2, L, p_max=25)
    tau = 250 / a
    X = 50 + a * tau
    xi = np.linspace(-8, 8, 161)
    f = finite_beam_field(CASE2, a, tau, X + xi, modes=m, x0=50)
    ss = steady_deflection(CASE2, a, xi)
    assert np.abs(f[0] - ss).max() < 0.05 * np.abs(ss).max()


def test_field_matches_moving_point():
    m = finite_beam_modes(CASE1, 100, p_max=10)
    r = finite_beam_response(CASE1, 0.5, modes=m, x0=10, tau=[40.0, 100.0])
    for t, x, w in zip(r.tau, r.position, r.w):
        assert finite_beam_field(CASE1, 0.5, t, [x], modes=m, x0=10)[0, 0] == pytest.approx(w, rel=1e-12)


def _growth(alpha, Ls=(200, 400), p_max=12):
    out = []
    for L in Ls:
        m = finite_beam_modes(CASE1, L, p_max=p_max)
        r = finite_beam_response(CASE1, alpha, modes=m, x0=0.1 * L, n_tau=1500)
        sel = (r.position > 0.3 * L) & (r.position < 0.9 * L)
        out.append(np.abs(r.w[sel]).max())
    return out[1] / out[0]


def test_resonance_at_cv_and_at_fcv():
    """Case 1: at CV2 and at the FCV the moving-point deflection grows with the travelled
    distance (≈ √2 for twice the beam), off resonance it does not (the paper's FCV)."""
    res = critical_velocities(CASE1, digits=10)
    cv2 = float(next(r.alpha for r in res if r.label == "CV2"))
    fcv = float(res[3].alpha)
    assert res[3].kind == "FCV"
    assert _growth(cv2) > 1.25
    assert _growth(fcv) > 1.2
    for off in (0.75, 0.84):
        assert _growth(off) < 1.1


def test_arguments():
    with pytest.raises(ValueError, match="undamped"):
        finite_beam_modes(TrackParams.preset("track"), 50)
    m = finite_beam_modes(TrackParams.preset("track"), 50, p_max=5, ignore_damping=True)
    assert m.params.undamped
    with pytest.raises(ValueError, match="length"):
        finite_beam_modes(CASE2, -1)
    with pytest.raises(ValueError, match="n_modes"):
        finite_beam_modes(CASE2, 10, n_modes=0)
    with pytest.raises(ValueError, match="x0"):
        finite_beam_response(CASE2, 0.3, length=10, x0=20)
    with pytest.raises(ValueError, match="tau"):
        finite_beam_response(CASE2, 0.3, length=10, x0=1, tau=[100.0])
    with pytest.raises(ValueError, match="alpha"):
        finite_beam_response(CASE2, 0, length=10)
    with pytest.raises(ValueError, match="x must"):
        finite_beam_field(CASE2, 0.3, 1.0, [20.0], length=10, x0=1)


def test_records():
    m = finite_beam_modes(CASE2, 20, n_modes=3)
    assert len(m.to_records()) == 3 and m.n_modes == 9
    r = finite_beam_response(CASE2, 0.3, modes=m, x0=2, n_tau=5)
    assert len(r.to_records()) == 5
