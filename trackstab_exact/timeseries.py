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
at τ = 0), of order 1/(ηM q_max²).

Accuracy checks (:func:`sam_time_series` warns with :class:`~trackstab_exact.AccuracyWarning`
and the value it needs, and records the estimates in the result).  By Poisson's summation the
trapezoidal sum is exactly Σ_m e^{−2πma/dq} w̃(τ + 2πm/dq): the terms m < 0 vanish only while
τ < 2π/dq (causality), so **dq < 2π/τ_max** is required, and the first alias m = 1 is below
``rtol`` (relative, for a bounded motion) when **dq ≤ 2πa/ln(1/rtol)**.  The truncated tail
contributes at most 1/(π ηM q_max²) (|∫_Q^∞ sin(qτ)/q³ dq| ≤ 1/(2Q²)), compared with the size
of the response (max |w̃|, or the static deflection 4ηC K(0, 0)/π): **q_max ≥ (π ηM rtol
w_scale)^(−1/2)**.  For an unstable motion the abscissa a must also exceed the growth rate.

The undamped track is refused, as by the Green's-function route (:func:`trackstab_exact.green_kernel`):
both methods are defined here as the limit of vanishing damping (``params.with_damping(small)``).  Every τ is independent: the K values are computed once
(vectorized float path of :func:`trackstab_exact.equivalent_flexibility.flexibility`, with its automatic
precision fallback) and reused.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from trackstab_exact.core.checks import check_params, check_rtol, positive
from trackstab_exact.core.numbers import to_fraction
from trackstab_exact.guards import require_damped
from trackstab_exact.errors import AccuracyWarning
from trackstab_exact.params import short_text
from trackstab_exact.results import ArrayResult, TableMixin

__all__ = ["sam_time_series", "sam_transform", "SamConvergence", "sam_convergence", "SamTimeSeries"]

#: The CLI's (and the paper's Fig. 21b) quadrature settings: a, q_max, dq.
DEFAULT_A, DEFAULT_Q_MAX, DEFAULT_DQ = "1e-4", "2.5", "5e-5"


def _grid(a, q_max, dq):
    a_ = float(positive(a, "a"))
    qm = float(positive(q_max, "q_max"))
    d = float(positive(dq, "dq"))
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

    ``method="residue"``: K from :func:`trackstab_exact.equivalent_flexibility.flexibility` (the
    semi-analytical method); ``"green"``: K from the Green's route
    (:func:`trackstab_exact.green.green_flexibility`) — an independent check.
    """
    params = check_params(params)
    eM = float(positive(eta_M, "eta_M"))
    eC = float(positive(eta_C, "eta_C"))
    a = positive(alpha, "alpha")
    q = np.asarray(q, dtype=complex)
    if method == "residue":
        from trackstab_exact.equivalent_flexibility import flexibility
        K = flexibility(params, float(a), q)
    elif method == "green":
        from trackstab_exact.green import green_flexibility
        K = green_flexibility(params, a, q)
    else:
        raise ValueError(f"method must be 'residue' or 'green', got {method!r}")
    K = np.asarray(K, dtype=complex)
    return 4 * eC * K / (1j * q * (np.pi - 2 * eM * q * q * K))


class SamTimeSeries(ArrayResult, TableMixin):
    """w̃(0, τ) by the semi-analytical method (result of :func:`sam_time_series`).

    A float numpy array of the shape of ``taus`` (arithmetic, indexing and numpy functions
    work as on the bare array, which is :attr:`values`) that prints τ and w̃ (head and tail of
    long series), converts (``to_frame()``, ``to_csv()``) and plots (:meth:`plot`).  The
    inputs and the accuracy estimates are attributes: ``tau``, ``a``, ``q_max``, ``dq``,
    ``rtol``, ``error_alias`` (first alias e^{−2πa/dq}, or inf when τ_max ≥ 2π/dq),
    ``error_truncation`` (tail bound relative to ``w_scale``), ``ok`` (both ≤ rtol).
    """

    guarantee: ClassVar[str] = ("a-posteriori: alias, causality and tail bounds (error_alias, "
                                "error_truncation, ok); K from flexibility float mode to its rtol")

    def _n_records(self) -> int:
        return int(self.size)

    def _records_at(self, idx) -> list[dict]:
        t = np.broadcast_to(self._meta["tau"], self.shape).ravel()
        w = self.values.ravel()
        return [{"tau": float(t[i]), "w": float(w[i])} for i in idx]

    def to_records(self) -> list[dict]:
        return self._records_at(range(self.size))

    @property
    def table_title(self) -> str:  # type: ignore[override]
        m = self._meta
        flag = "" if m["ok"] else "  [accuracy warning: see error_alias, error_truncation]"
        return (f"semi-analytical w̃(0, τ) (Eq. 120) at α = {short_text(m['alpha'])}, ηM = {short_text(m['eta_M'])}; "
                f"a = {m['a']:g}, q_max = {m['q_max']:g}, dq = {m['dq']:g}{flag}")

    def plot(self, ax=None, **kw):
        """w̃(0, τ) against τ."""
        import matplotlib.pyplot as plt

        if ax is None:
            fig, ax = plt.subplots(figsize=(9, 3.8), layout="constrained")
        t = np.broadcast_to(self._meta["tau"], self.shape).ravel()
        o = np.argsort(t, kind="stable")
        ax.plot(t[o], self.values.ravel()[o], **({"lw": 0.8, "label": "SAM (Eq. 120)"} | kw))
        ax.set_xlabel("τ")
        ax.set_ylabel("w̃(0, τ)")
        ax.set_title(self.table_title, fontsize=8)
        ax.legend(fontsize=7)
        return ax.figure


def sam_accuracy(params, alpha, eta_M, tau_max: float, a: float, q_max: float, dq: float, rtol: float,
                 w_scale: float) -> dict:
    """The a-priori error estimates of :func:`sam_time_series` (module docstring) and the settings
    they call for: a dict with ``error_alias``, ``error_truncation``, ``dq_needed``,
    ``q_max_needed`` and ``messages`` (one per violated condition)."""
    eM = float(to_fraction(eta_M, "eta_M"))
    period = 2 * math.pi / dq
    lnr = math.log(1 / rtol)
    dq_alias = 2 * math.pi * a / lnr
    dq_past = 2 * math.pi / tau_max if tau_max > 0 else math.inf
    dq_needed = 0.99 * min(dq_alias, dq_past)
    err_alias = math.inf if tau_max >= period else math.exp(-2 * math.pi * a / dq)
    scale = max(w_scale, 1e-300)
    err_trunc = 1 / (math.pi * eM * q_max * q_max) / scale
    q_needed = math.sqrt(1 / (math.pi * eM * rtol * scale))
    msgs = []
    if tau_max >= period:
        msgs.append(f"dq = {dq:g} is too coarse for τ up to {tau_max:g}: the trapezoidal rule repeats "
                    f"the response with period 2π/dq = {period:.4g} < τ_max, so earlier times alias in; "
                    f"use dq ≤ {dq_needed:.3g}")
    elif err_alias > rtol:
        msgs.append(f"dq = {dq:g} is too coarse for rtol = {rtol:g}: the first alias e^(-2πa/dq) = "
                    f"{err_alias:.2g} (a = {a:g}); use dq ≤ {dq_needed:.3g} (or a larger a)")
    if err_trunc > rtol:
        msgs.append(f"q_max = {q_max:g} is too small for rtol = {rtol:g}: the truncated tail of "
                    f"W ~ 2i/(ηM q³) may contribute {err_trunc:.2g} of the response; use q_max ≥ {q_needed:.3g}")
    return dict(error_alias=err_alias, error_truncation=err_trunc, dq_needed=dq_needed,
                q_max_needed=q_needed, messages=msgs)


def sam_time_series(params, alpha, eta_M, taus, a=DEFAULT_A, q_max=DEFAULT_Q_MAX, dq=DEFAULT_DQ, *, eta_C=1,
                    method: str = "residue", chunk: int = 2_000_000, rtol: float = 1e-3) -> SamTimeSeries:
    """w̃(0, τ) by the semi-analytical method (Eq. 120) at every τ in ``taus``.

    Parameters
    ----------
    params : TrackParams (damped);  alpha : α > 0;  eta_M : ηM > 0
    taus : array of τ ≥ 0 (any order; each value is computed independently)
    a : the Bromwich abscissa (contour q = −ia + q_r), > 0 and above the growth rate of an
        unstable motion (default 1e-4)
    q_max, dq : trapezoidal rule on q_r ∈ [0, q_max] with step dq (defaults 2.5 and 5e-5, the
        paper's Fig. 21b and the CLI's: 50,000 values)
    eta_C : force ratio ηC;  method : "residue" (flexibility) or "green" (see sam_transform)
    chunk : number of (τ, q_r) pairs evaluated at once (memory)
    rtol : requested relative accuracy: a dq or q_max too coarse for it (module docstring) gives
        an :class:`~trackstab_exact.AccuracyWarning` naming the value needed

    Returns
    -------
    SamTimeSeries
        A numpy array of w̃(0, τ), the shape of ``taus``, with the settings and the error
        estimates as attributes.
    """
    params = check_params(params)
    require_damped(params, "sam_time_series")
    a_, qr, wts = _grid(a, q_max, dq)
    rtol = check_rtol(rtol)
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
    # the size of the response: the series itself, or the static deflection 4 ηC K(0, 0)/π
    K0 = complex(_k00(params, alpha))
    w_scale = max(float(np.max(np.abs(out))) if out.size else 0.0,
                  abs(4 * float(to_fraction(eta_C, "eta_C")) * K0.real / math.pi))
    acc = sam_accuracy(params, alpha, eta_M, float(flat.max()) if flat.size else 0.0, a_, float(qr[-1]),
                       float(qr[1] - qr[0]), rtol, w_scale)
    for msg in acc["messages"]:
        warnings.warn(f"sam_time_series: {msg}", AccuracyWarning, stacklevel=2)
    return SamTimeSeries(out.reshape(t.shape), params=params, alpha=to_fraction(alpha, "alpha"),
                         eta_M=to_fraction(eta_M, "eta_M"), tau=t.copy(), a=a_, q_max=float(qr[-1]),
                         dq=float(qr[1] - qr[0]), eta_C=to_fraction(eta_C, "eta_C"), rtol=rtol,
                         error_alias=acc["error_alias"], error_truncation=acc["error_truncation"],
                         dq_needed=acc["dq_needed"], q_max_needed=acc["q_max_needed"], w_scale=w_scale,
                         ok=not acc["messages"])


def _k00(params, alpha):
    from trackstab_exact.equivalent_flexibility import flexibility
    return flexibility(params, float(to_fraction(alpha, "alpha")), 0.0)


@dataclass(frozen=True)
class SamConvergence(TableMixin):
    """Convergence table of :func:`sam_time_series` in (a, q_max, dq) (Sec. 5.5 checks)."""

    taus: np.ndarray = field(repr=False)
    rows: tuple
    final_value: float

    guarantee: ClassVar[str] = ("convergence check: RMS differences between the series of several "
                                "(a, q_max, dq); no bound")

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
    t = np.asarray(taus, dtype=float).ravel()
    if not settings:
        raise ValueError("settings must list at least one (a, q_max, dq)")
    tt = np.concatenate([[0.0], t])
    series = [sam_time_series(params, alpha, eta_M, tt, a, qm, d, eta_C=eta_C, method=method)
              for a, qm, d in settings]
    ref = series[reference][1:]
    rms_ref = float(np.sqrt(np.mean(ref ** 2)))
    K0 = complex(_k00(params, alpha))
    fv = 4 * float(to_fraction(eta_C, "eta_C")) * K0.real / math.pi
    rows = []
    for (a, qm, d), s in zip(settings, series):
        qmf, df = float(to_fraction(qm, "q_max")), float(to_fraction(d, "dq"))
        rows.append({"a": float(to_fraction(a, "a")), "q_max": qmf, "dq": df, "points": int(round(qmf / df)) + 1,
                     "w(0)": float(s[0]), "w(last)": float(s[-1]),
                     "rms_diff_rel": float(np.sqrt(np.mean((s[1:] - ref) ** 2)) / rms_ref)})
    return SamConvergence(taus=t, rows=tuple(rows), final_value=fv)
