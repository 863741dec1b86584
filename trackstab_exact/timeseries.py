"""Semi-analytical time series of the beam under the moving mass (Sec. 5.5, Eqs. 38–41, 120).

With rigid contact the Laplace transform (q̄ = iq, time factor e^{iqτ}) of the deflection under
the mass is (Eq. 38)

    W̃(0, q) = 4 ηC K(0, q) / (i q (π − 2 ηM q² K(0, q))),

and w̃(0, τ) is its inverse Laplace transform along the Bromwich line q̄ = a + i q_r, i.e.
q = −ia + q_r with a > 0 (Eq. 41):

    w̃(0, τ) = (1/2π) ∫_{−∞}^{∞} W̃(0, −ia + q_r) e^{i(−ia + q_r)τ} dq_r
            = (e^{aτ}/π) ∫_0^∞ Re[W̃(0, −ia + q_r) e^{i q_r τ}] dq_r               (Eq. 120)

using W̃(0, −ia − q_r) = conj W̃(0, −ia + q_r) (w̃ is real).  The factors check out:
(1/2π)·4/(i q) = −2i/(π q) is Eq. 120's 2iηC K/(q π(…)) with its minus sign lost in the
extraction, and the form above is right (docs/errata.md, entry 7).  Checks: the final-value
theorem gives w̃(0, ∞) = lim q̄W̃ = 4 ηC K(0, 0)/π for a stable motion, and w̃(0, 0) = 0.

Quadrature: the trapezoidal rule on q_r = 0, dq, …, q_max, half weight at q_r = 0 (and at
q_max).  By the symmetry the half-line rule *is* the full-line trapezoidal rule, which for this
analytic integrand is exponentially accurate in the step: its error is the periodization of
e^{−aτ}w̃(τ) with period 2π/dq, i.e. a relative error ≈ e^{−2πa/dq} (the paper's a = 1e-4,
dq = 5e-5 give e^{−12.6}); the same integrand resolves a near-real pole at distance ≥ a from the
contour when dq ≲ a.  Truncation at q_max leaves the tail of W̃ ~ 2i/(ηM q³) (purely oscillatory
at τ = 0), of order 1/(ηM q_max²).  Every τ is independent: the K values are computed once
(vectorized float path of :func:`trackstab_exact.flexibility.flexibility`, with its automatic
precision fallback) and reused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from trackstab_exact._numbers import to_fraction
from trackstab_exact.params import TrackParams
from trackstab_exact.results import TableMixin

__all__ = ["sam_time_series", "sam_transform", "SamConvergence", "sam_convergence"]


def _positive(x, name) -> Fraction:
    f = to_fraction(x, name)
    if f <= 0:
        raise ValueError(f"{name} must be > 0, got {x!r}")
    return f


def _grid(a, q_max, dq):
    a_ = float(_positive(a, "a"))
    qm = float(_positive(q_max, "q_max"))
    d = float(_positive(dq, "dq"))
    m = int(round(qm / d))
    if m < 2:
        raise ValueError(f"q_max/dq must be >= 2, got {qm}/{d}")
    if m > 20_000_000:
        raise ValueError(f"{m} quadrature points requested; increase dq")
    qr = np.arange(m + 1) * d
    wts = np.full(m + 1, d)
    wts[0] = wts[-1] = d / 2
    return a_, qr, wts


def sam_transform(params, alpha, eta_M, q, *, eta_C=1, method: str = "residue") -> np.ndarray:
    """W̃(0, q) = 4ηC K(0, q)/(iq(π − 2ηM q² K(0, q))) (Eq. 38) at complex q (Im q < 0).

    ``method="residue"``: K from :func:`trackstab_exact.flexibility.flexibility` (the
    semi-analytical method); ``"green"``: K from the Green's route
    (:func:`trackstab_exact.green.green_flexibility`) — an independent check.
    """
    if not isinstance(params, TrackParams):
        raise ValueError(f"params must be a TrackParams, got {type(params).__name__}")
    eM = float(_positive(eta_M, "eta_M"))
    eC = float(_positive(eta_C, "eta_C"))
    a = to_fraction(alpha, "alpha")
    if a <= 0:
        raise ValueError(f"alpha must be > 0, got {alpha!r}")
    q = np.asarray(q, dtype=complex)
    if method == "residue":
        from trackstab_exact.flexibility import flexibility
        K = flexibility(params, float(a), q)
    elif method == "green":
        from trackstab_exact.green import green_flexibility
        K = green_flexibility(params, a, q)
    else:
        raise ValueError(f"method must be 'residue' or 'green', got {method!r}")
    K = np.asarray(K, dtype=complex)
    return 4 * eC * K / (1j * q * (np.pi - 2 * eM * q * q * K))


def sam_time_series(params, alpha, eta_M, taus, a, q_max, dq, *, eta_C=1, method: str = "residue",
                    chunk: int = 2_000_000) -> np.ndarray:
    """w̃(0, τ) by the semi-analytical method (Eq. 120) at every τ in ``taus``.

    Parameters
    ----------
    params : TrackParams;  alpha : α > 0;  eta_M : ηM > 0
    taus : array of τ ≥ 0 (any order; each value is computed independently)
    a : the Bromwich abscissa (contour q = −ia + q_r), > 0 and above the growth rate of an
        unstable motion
    q_max, dq : trapezoidal rule on q_r ∈ [0, q_max] with step dq (the paper's Fig. 21b:
        a = 1e-4, q_max = 2.5, dq = 5e-5, i.e. 50,000 values)
    eta_C : force ratio ηC;  method : "residue" (flexibility) or "green" (see sam_transform)
    chunk : number of (τ, q_r) pairs evaluated at once (memory)

    Returns
    -------
    numpy array of w̃(0, τ), the shape of ``taus``.
    """
    a_, qr, wts = _grid(a, q_max, dq)
    t = np.asarray(taus, dtype=float)
    if not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ValueError("taus must be finite and >= 0")
    W = sam_transform(params, alpha, eta_M, qr - 1j * a_, eta_C=eta_C, method=method)
    Wr = W.real * wts
    Wi = W.imag * wts
    flat = t.ravel()
    out = np.empty(flat.size)
    step = max(1, int(chunk) // qr.size)
    for s in range(0, flat.size, step):
        tt = flat[s:s + step]
        ph = np.outer(tt, qr)
        out[s:s + step] = np.cos(ph) @ Wr - np.sin(ph) @ Wi
    out *= np.exp(a_ * flat) / np.pi
    return out.reshape(t.shape)


@dataclass(frozen=True)
class SamConvergence(TableMixin):
    """Convergence table of :func:`sam_time_series` in (a, q_max, dq) (Sec. 5.5 checks)."""

    taus: np.ndarray = field(repr=False)
    rows: tuple
    final_value: float

    table_title = "semi-analytical series: convergence in a, q_max, dq"

    def to_records(self) -> list[dict]:
        return [dict(r) for r in self.rows]


def sam_convergence(params, alpha, eta_M, taus, settings, *, reference=0, eta_C=1,
                    method: str = "residue") -> SamConvergence:
    """Run :func:`sam_time_series` for each (a, q_max, dq) in ``settings``; tabulate w̃(0, 0),
    the last value, and the RMS difference (relative to the RMS of the reference series) to
    the series of ``settings[reference]`` — the paper's checks of Sec. 5.5.

    ``final_value`` is 4 ηC K(0, 0)/π, the long-time value of a stable motion.
    """
    from trackstab_exact.flexibility import flexibility
    t = np.asarray(taus, dtype=float).ravel()
    if not settings:
        raise ValueError("settings must list at least one (a, q_max, dq)")
    tt = np.concatenate([[0.0], t])
    series = [sam_time_series(params, alpha, eta_M, tt, a, qm, d, eta_C=eta_C, method=method)
              for a, qm, d in settings]
    ref = series[reference][1:]
    rms_ref = float(np.sqrt(np.mean(ref ** 2)))
    K0 = complex(flexibility(params, float(to_fraction(alpha, "alpha")), 0.0))
    fv = 4 * float(to_fraction(eta_C, "eta_C")) * K0.real / math.pi
    rows = []
    for (a, qm, d), s in zip(settings, series):
        qmf, df = float(to_fraction(qm, "q_max")), float(to_fraction(d, "dq"))
        rows.append({"a": float(to_fraction(a, "a")), "q_max": qmf, "dq": df, "points": int(round(qmf / df)) + 1,
                     "w(0)": float(s[0]), "w(last)": float(s[-1]),
                     "rms_diff_rel": float(np.sqrt(np.mean((s[1:] - ref) ** 2)) / rms_ref)})
    return SamConvergence(taus=t, rows=tuple(rows), final_value=fv)
