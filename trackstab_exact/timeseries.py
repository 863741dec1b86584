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

Contact spring
--------------
With a linear (bilateral) spring κc between mass and rail — the model of the Green's-function
route, Eqs. 103–109, with the contact force η̃Pc = (κc/2)(z̃ − w̃(0, τ)) (z̃ the mass, downward
positive; docs/errata.md, entry 1) and no loss of contact — the transforms (from rest) of the
mass equation (ηM/2) z̃'' = ηC − η̃Pc (Eq. 106), −(ηM/2) q² Z̃ = ηC/(iq) − P̃, of the rail under
the contact force (Eqs. 105, 108), W̃ = 8 G_w(0, 0, iq) P̃ = (4/π) K P̃, and of the spring
(Eq. 107), Z̃ − W̃ = 2P̃/κc, give with K_c = K(0, q) + π/(2κc)

    P̃ = (ηC/(iq)) / (1 − (2ηM q²/π) K_c),
    W̃(0, q) = (4/π) K P̃ = 4 ηC K / (i q (π − 2 ηM q² K_c)),
    Z̃(q) = (4/π) K_c P̃ = 4 ηC K_c / (i q (π − 2 ηM q² K_c)).

The spring adds the constant π/(2κc) to K in the characteristic equation only (it is
1 − Z − ηM q²/κc = 0 of :func:`~trackstab_exact.characteristic_root`); κc → ∞ is Eq. 38 with
an error O(1/κc); with rigid contact the mass moves with the rail, Z̃ = W̃.  Long-time values of a
stable motion: 4ηC K(0, 0)/π for the rail, 4ηC K(0, 0)/π + 2ηC/κc for the mass (the static
compression of the spring).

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
contributes at most (ηC/(π ηM q_max²)) e^{aτ} min(1, 4/(τ q_max)) at τ (|∫_Q^∞ sin(qτ)/q³ dq| ≤
1/(2Q²), and ≤ 2/(τQ³) by parts; the factor e^{aτ} of Eq. 120 amplifies it at large aτ), whose
maximum over [0, τ_max] (:func:`tail_amplification`) is compared with the size of the response
(max |w̃|, or the static deflection 4ηC K(0, 0)/π): at small aτ_max this asks for **q_max ≥
(π ηM rtol w_scale/ηC)^(−1/2)**; with a spring the rail's tail is |K/K_c| times the mass's, which
is the rigid one.  The rounding errors of the sum are amplified by e^{aτ} as well: the bound of
:mod:`trackstab_exact.core.fourier_sums` times e^{aτ}/π, relative to the size of the response
(``error_rounding``), must stay below ``rtol``.

For an unstable motion the abscissa a must also exceed the growth rate: a pole of W̃ right of the
contour is left out of the inverse transform (the series misses the growing mode and is not zero
before τ = 0: the inverse transform then returns minus that mode at τ < 0).  The series is
therefore also evaluated at a few τ in [−max(τ_max, 1), −1] (within a quarter of the period
2π/dq), where the true response is zero; a value there (``error_causality``, relative to the size
of the response) above ``rtol`` and three times the tail (its τ = 0 bound: e^{aτ} < 1 there) and
alias bounds warns that ``a`` is below the growth rate.  This is a check, not a bound: a growing
mode too weakly excited to show at τ < 0 is not seen.

The undamped track is refused, as by the Green's-function route (:func:`trackstab_exact.green_kernel`):
both methods are defined here as the limit of vanishing damping (``params.with_damping(small)``).  The K values
are computed once (vectorized float path of :func:`trackstab_exact.equivalent_flexibility.flexibility`, with its
automatic precision fallback) and reused for every τ.  The sums over the nodes: on a uniform grid of τ (16
distinct values or more, as ``np.arange`` gives) by the chirp-z transform in O((N + M) log(N + M)) for N nodes
and M times, other τ directly (N·M cosines and sines), both from
:mod:`trackstab_exact.core.fourier_sums` with their rounding bounds; every τ is computed independently.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from fractions import Fraction
from typing import ClassVar

import numpy as np

from trackstab_exact.core.checks import check_rtol, positive
from trackstab_exact.core.fourier_sums import chirp_sums, direct_sums, uniform_grid
from trackstab_exact.guards import check_params
from trackstab_exact.core.numbers import to_fraction
from trackstab_exact.green.arguments import contact_stiffness
from trackstab_exact.guards import require_damped
from trackstab_exact.errors import AccuracyWarning
from trackstab_exact.params import short_text
from trackstab_exact.results import ArrayResult, TableMixin

__all__ = ["sam_time_series", "sam_transform", "SamConvergence", "sam_convergence", "SamTimeSeries"]

#: The CLI's (and the paper's Fig. 21b) quadrature settings: a, q_max, dq.
DEFAULT_A, DEFAULT_Q_MAX, DEFAULT_DQ = "1e-4", "2.5", "5e-5"

#: what the series can be of: the rail under the mass w̃(0, τ), or the mass z̃(τ)
WHAT = ("rail", "mass")

#: number of τ < 0 at which the series is evaluated for the causality check
_N_PROBE = 24

#: up to this many (τ, q_r) pairs the series is summed directly, above on a uniform τ grid by FFTs
_DIRECT_MAX = 200_000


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


def _check_what(what) -> str:
    if what not in WHAT:
        raise ValueError(f"what must be 'rail' or 'mass', got {what!r}")
    return what


def _flexibility_values(params, alpha, q, method):
    """K(0, q) at the complex q by the residue route or by the Green's route."""
    a = positive(alpha, "alpha")
    if method == "residue":
        from trackstab_exact.equivalent_flexibility import flexibility
        K = flexibility(params, float(a), q)
    elif method == "green":
        from trackstab_exact.green import green_flexibility
        K = green_flexibility(params, a, q)
    else:
        raise ValueError(f"method must be 'residue' or 'green', got {method!r}")
    return np.asarray(K, dtype=complex)


def _transform_from_k(K, q, eM, eC, kc, what):
    """W̃ (``what="rail"``) or Z̃ (``"mass"``) from K(0, q); ``kc`` float or None (rigid)."""
    if kc is None:
        return 4 * eC * K / (1j * q * (np.pi - 2 * eM * q * q * K))
    Kc = K + np.pi / (2 * kc)
    return 4 * eC * (K if what == "rail" else Kc) / (1j * q * (np.pi - 2 * eM * q * q * Kc))


def sam_transform(params, alpha, eta_M, q, *, eta_C=1, kappa_c=None, what: str = "rail",
                  method: str = "residue") -> np.ndarray:
    """The Laplace transform under the moving mass at complex q (Im q < 0; q̄ = iq).

    Rigid contact (``kappa_c=None``): W̃(0, q) = 4ηC K(0, q)/(iq(π − 2ηM q² K(0, q))) (Eq. 38),
    the rail under the mass, which the mass follows.  With a linear contact spring κc
    (Eqs. 103–107, no loss of contact; module docstring), K_c = K(0, q) + π/(2κc) and

    * ``what="rail"``: W̃(0, q) = 4ηC K(0, q)/(iq(π − 2ηM q² K_c));
    * ``what="mass"``: Z̃(q) = 4ηC K_c/(iq(π − 2ηM q² K_c)).

    Parameters
    ----------
    params : TrackParams
    alpha : number
        Velocity ratio α > 0.
    eta_M : number
        Moving-mass ratio ηM > 0.
    q : complex or array of complex
        Transform variable (time factor e^{iqτ}); the Bromwich line of Eq. 120 is q = −ia + q_r.
    eta_C : number, optional
        Force ratio ηC > 0 (default 1).
    kappa_c : number or None, optional
        Contact stiffness κc > 0; None (default) for the rigid contact.
    what : {"rail", "mass"}, optional
        The rail under the mass w̃(0, ·) (default) or the mass z̃ (equal for the rigid contact).
    method : {"residue", "green"}, optional
        ``"residue"``: K from :func:`trackstab_exact.equivalent_flexibility.flexibility` (the
        semi-analytical method); ``"green"``: K from the Green's route
        (:func:`trackstab_exact.green.green_flexibility`) — an independent check.  The spring
        enters both the same way (the constant π/(2κc)).

    Returns
    -------
    numpy.ndarray
        Complex values of the shape of ``q``.

    Examples
    --------
    The transform of the rail deflection under a mass ηM = 10 at α = 0.5 (Case 4, damping 0.01)
    at two frequencies, the transform that :func:`sam_time_series` inverts:

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> w = sam_transform(P, "0.5", 10, [0.5, 1.0])
    >>> [complex(round(z.real, 6), round(z.imag, 6)) for z in w]
    [(-0.336825+1.409855j), (-0.026317+0.177073j)]
    """
    params = check_params(params)
    eM = float(positive(eta_M, "eta_M"))
    eC = float(positive(eta_C, "eta_C"))
    kc = contact_stiffness(kappa_c)
    what = _check_what(what)
    q = np.asarray(q, dtype=complex)
    K = _flexibility_values(params, alpha, q, method)
    return _transform_from_k(K, q, eM, eC, None if kc is None else float(kc), what)


class SamTimeSeries(ArrayResult, TableMixin):
    """w̃(0, τ) (or z̃(τ)) by the semi-analytical method (result of :func:`sam_time_series`).

    A float numpy array of the shape of ``taus`` (arithmetic, indexing and numpy functions
    work as on the bare array, which is :attr:`values`) that prints τ and the series (head and
    tail of long series), converts (``to_frame()``, ``to_csv()``) and plots (:meth:`plot`).  The
    inputs and the accuracy estimates are attributes: ``tau``, ``kappa_c`` (None: rigid contact),
    ``what`` ("rail": w̃(0, τ), column ``w``; "mass": z̃(τ), column ``z``), ``a``, ``q_max``,
    ``dq``, ``rtol``, ``error_alias`` (first alias e^{−2πa/dq}, or inf when τ_max ≥ 2π/dq),
    ``error_truncation`` (tail bound relative to ``w_scale``), ``error_causality`` (max |series|
    at τ < 0 relative to ``w_scale``, where the true response is 0), ``error_rounding`` (bound of
    the summation's rounding error, amplified by e^{aτ}, relative to ``w_scale``), ``ok`` (no
    check failed).

    ``to_physical(scaling, load=None)`` gives the series in seconds and millimetres (columns
    ``t_s``, ``w_mm`` or ``z_mm``), the load P defaulting to the weight M g of the moving mass
    (:meth:`trackstab_exact.results.TableMixin.to_physical`).
    """

    guarantee: ClassVar[str] = ("a-posteriori: alias, causality, tail and rounding bounds (error_alias, "
                                "error_truncation, error_causality, error_rounding, ok); K from flexibility "
                                "float mode to its rtol")

    @property
    def _column(self) -> str:
        return "z" if self._meta.get("what") == "mass" else "w"

    def _n_records(self) -> int:
        return int(self.size)

    def _records_at(self, idx) -> list[dict]:
        t = np.broadcast_to(self._meta["tau"], self.shape).ravel()
        w = self.values.ravel()
        col = self._column
        return [{"tau": float(t[i]), col: float(w[i])} for i in idx]

    def table_rows(self) -> list[dict]:
        return self._records_at(range(self.size))

    @property
    def _symbol(self) -> str:
        return "z̃(τ)" if self._column == "z" else "w̃(0, τ)"

    @property
    def table_title(self) -> str:  # type: ignore[override]
        m = self._meta
        flag = "" if m["ok"] else ("  [accuracy warning: see error_alias, error_truncation, error_causality, "
                                   "error_rounding]")
        kc = m.get("kappa_c")
        contact = "" if kc is None else f", κc = {short_text(kc)}"
        return (f"semi-analytical {self._symbol} (Eq. 120) at α = {short_text(m['alpha'])}, "
                f"ηM = {short_text(m['eta_M'])}{contact}; a = {m['a']:g}, q_max = {m['q_max']:g}, "
                f"dq = {m['dq']:g}{flag}")

    def plot(self, ax=None, **kw):
        """The series against τ."""
        import matplotlib.pyplot as plt

        if ax is None:
            fig, ax = plt.subplots(figsize=(9, 3.8), layout="constrained")
        t = np.broadcast_to(self._meta["tau"], self.shape).ravel()
        o = np.argsort(t, kind="stable")
        kc = self._meta.get("kappa_c")
        label = "SAM (Eq. 120)" if kc is None else f"SAM (Eq. 120), κc = {short_text(kc)}"
        ax.plot(t[o], self.values.ravel()[o], **({"lw": 0.8, "label": label} | kw))
        ax.set_xlabel("τ")
        ax.set_ylabel(self._symbol)
        ax.set_title(self.table_title, fontsize=8)
        ax.legend(fontsize=7)
        return ax.figure


def tail_amplification(a: float, q_max: float, tau_max: float) -> float:
    """max over τ ∈ [0, τ_max] of e^{aτ} min(1, 4/(τ q_max)): the factor by which the truncated
    tail of Eq. 120 at τ exceeds its bound at τ = 0 (module docstring).

    The tail integral of W ~ 2i/(ηM q³) is bounded by 1/(2 q_max²) and, integrated by parts, by
    2/(τ q_max³); the series multiplies it by e^{aτ}.  The product rises up to τ = 4/q_max; beyond,
    e^{aτ} 4/(τ q_max) has one critical point, τ = 1/a, a minimum, so the maximum over [0, τ_max]
    is at τ = 4/q_max or at τ_max.

    >>> tail_amplification(1e-4, 2.5, 5000.0) == math.exp(1e-4 * 1.6)
    True
    """
    if tau_max <= 0:
        return 1.0
    t1 = min(4.0 / q_max, tau_max)
    return max(math.exp(a * t1), math.exp(a * tau_max) * min(1.0, 4.0 / (tau_max * q_max)))


def _q_max_needed(a, tau_max, base, rtol):
    """The smallest q_max with tail_amplification(a, q_max, τ_max) · base / q_max² ≤ rtol (bisection
    in log q_max between the bounds that amplification 1 and e^{aτ_max} give)."""
    lo = math.sqrt(base / rtol)
    hi = lo * math.exp(a * tau_max / 2) * 1.0001
    for _ in range(60):
        mid = math.sqrt(lo * hi)
        if tail_amplification(a, mid, tau_max) * base / (mid * mid) <= rtol:
            hi = mid
        else:
            lo = mid
    return hi


def sam_accuracy(params, alpha, eta_M, tau_max: float, a: float, q_max: float, dq: float, rtol: float,
                 w_scale: float, *, eta_C=1, tail_factor: float = 1.0, rounding: float = 0.0) -> dict:
    """The a-priori error estimates of :func:`sam_time_series` (module docstring) and the settings
    they call for: a dict with ``error_alias``, ``error_truncation``, ``dq_needed``,
    ``q_max_needed`` and ``messages`` (one per violated condition, ``rounding`` included: the
    bound of the summation's rounding error relative to ``w_scale``).

    ``tail_factor`` scales the tail ηC/(π ηM q_max²) of the rigid contact (|K/K_c| near q_max
    for the rail under a contact spring); the tail at τ is amplified by e^{aτ}
    (:func:`tail_amplification`).
    """
    eM = float(to_fraction(eta_M, "eta_M"))
    eC = float(to_fraction(eta_C, "eta_C"))
    period = 2 * math.pi / dq
    lnr = math.log(1 / rtol)
    dq_alias = 2 * math.pi * a / lnr
    dq_past = 2 * math.pi / tau_max if tau_max > 0 else math.inf
    dq_needed = 0.99 * min(dq_alias, dq_past)
    err_alias = math.inf if tau_max >= period else math.exp(-2 * math.pi * a / dq)
    scale = max(w_scale / (eC * tail_factor), 1e-300)
    amp = tail_amplification(a, q_max, tau_max)
    err_trunc = amp / (math.pi * eM * q_max * q_max) / scale
    q_needed = _q_max_needed(a, tau_max, 1 / (math.pi * eM * scale), rtol)
    msgs = []
    if tau_max >= period:
        msgs.append(f"dq = {dq:g} is too coarse for τ up to {tau_max:g}: the trapezoidal rule repeats "
                    f"the response with period 2π/dq = {period:.4g} < τ_max, so earlier times alias in; "
                    f"use dq ≤ {dq_needed:.3g}")
    elif err_alias > rtol:
        msgs.append(f"dq = {dq:g} is too coarse for rtol = {rtol:g}: the first alias e^(-2πa/dq) = "
                    f"{err_alias:.2g} (a = {a:g}); use dq ≤ {dq_needed:.3g} (or a larger a)")
    if err_trunc > rtol:
        more = f" (amplified by e^(aτ) up to {amp:.3g}: a smaller a helps)" if amp > 2 else ""
        msgs.append(f"q_max = {q_max:g} is too small for rtol = {rtol:g}: the truncated tail of "
                    f"W ~ 2i/(ηM q³) may contribute {err_trunc:.2g} of the response{more}; "
                    f"use q_max ≥ {q_needed:.3g}")
    if rounding > rtol:
        msgs.append(f"the rounding errors of the sum, amplified by e^(aτ) = {math.exp(a * tau_max):.3g} at "
                    f"τ = {tau_max:g}, may reach {rounding:.2g} of the response; use a smaller abscissa a "
                    f"(above the growth rate) or a shorter range of τ")
    return dict(error_alias=err_alias, error_truncation=err_trunc, dq_needed=dq_needed,
                q_max_needed=q_needed, tail_amplification=amp, messages=msgs)


def _inverse(W, qr, wts, a, taus, chunk):
    """(e^{aτ}/π) Σ_k wts_k Re[W_k e^{i q_k τ}] at every τ of the flat array ``taus`` (Eq. 120),
    and the bound of its rounding error at each τ.

    τ on a uniform grid (of at least 16 distinct values): the chirp-z transform
    (:func:`~trackstab_exact.core.fourier_sums.chirp_sums`), whose rounding bound takes in the
    grid's deviation from t_0 + j h (q_max · dev Σ|c_k|); other τ: the direct sums."""
    c = np.empty(qr.size, dtype=complex)
    c.real, c.imag = W.real * wts, W.imag * wts
    dq = float(qr[1])
    grid = uniform_grid(taus) if taus.size * qr.size > _DIRECT_MAX else None
    if grid is None:
        out, bound = direct_sums(c, dq, taus, chunk, real=True)
    else:
        t0, h, m, j, dev = grid
        S, bound = chirp_sums(c, dq, t0, h, m)
        out = S.real[j]
        bound += float(qr[-1]) * dev * float(np.sum(np.abs(c)))
    scale = np.exp(a * taus) / np.pi
    return out * scale, bound * scale


def _causality_probe(W, qr, wts, a, tau_max, chunk) -> np.ndarray:
    """The series at τ < 0, where the true response is zero: ``_N_PROBE`` values of τ spaced
    geometrically from −1 to −max(τ_max, 1), kept within a quarter of the period 2π/dq."""
    dq = float(qr[1] - qr[0])
    far = min(max(tau_max, 1.0), 0.25 * 2 * math.pi / dq)
    t = -np.geomspace(min(1.0, far), far, _N_PROBE)
    return _inverse(W, qr, wts, a, t, chunk)[0]


def sam_time_series(params, alpha, eta_M, taus, a=DEFAULT_A, q_max=DEFAULT_Q_MAX, dq=DEFAULT_DQ, *, eta_C=1,
                    kappa_c=None, what: str = "rail", method: str = "residue", chunk: int = 2_000_000,
                    rtol: float = 1e-3) -> SamTimeSeries:
    """The series under the moving mass by the semi-analytical method (Eq. 120) at every τ in ``taus``.

    The inverse Laplace transform along q = −ia + q_r of W̃(0, q) (Eq. 38, rigid contact) or,
    with a linear contact spring κc (Eqs. 103–107, bilateral: no loss of contact), of W̃(0, q)
    or Z̃(q) from :func:`sam_transform` — the model that :func:`~trackstab_exact.green_time_series`
    integrates in time with ``unilateral=False``.

    Parameters
    ----------
    params : TrackParams
        The track (damped).
    alpha : number
        Velocity ratio α > 0.
    eta_M : number
        Moving-mass ratio ηM > 0.
    taus : array_like
        τ ≥ 0 (any order and shape; each value is computed independently).
    a : number, optional
        The Bromwich abscissa (contour q = −ia + q_r), > 0 and above the growth rate −Im q_M of
        an unstable motion (default 1e-4; see :func:`~trackstab_exact.contact_growth_rates`).
    q_max, dq : number, optional
        Trapezoidal rule on q_r ∈ [0, q_max] with step dq (defaults 2.5 and 5e-5, the paper's
        Fig. 21b and the CLI's: 50,000 values).
    eta_C : number, optional
        Force ratio ηC (default 1).
    kappa_c : number or None, optional
        Contact stiffness κc > 0 of a linear spring between mass and rail; None (default) for
        the rigid contact of Eq. 38.
    what : {"rail", "mass"}, optional
        The rail under the mass w̃(0, τ) (default) or the mass z̃(τ) (the same series for the
        rigid contact).
    method : {"residue", "green"}, optional
        How K(0, q) is computed (see :func:`sam_transform`).
    chunk : int, optional
        Number of (τ, q_r) pairs evaluated at once by the direct sums (memory); a uniform grid of
        τ goes through the chirp-z transform instead (module docstring).
    rtol : float, optional
        Requested relative accuracy: a dq or q_max too coarse for it, or a value at τ < 0 above
        it (an abscissa below the growth rate; module docstring), gives an
        :class:`~trackstab_exact.AccuracyWarning` naming the value needed.

    Returns
    -------
    SamTimeSeries
        A numpy array of the series, the shape of ``taus``, with the settings (``kappa_c``,
        ``what``, ``a``, ``q_max``, ``dq``, ``eta_C``) and the error estimates (``error_alias``,
        ``error_truncation``, ``error_causality``, ``error_rounding``, ``ok``) as attributes.

    Examples
    --------
    >>> import numpy as np
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case3").with_damping("0.01")
    >>> rail = sam_time_series(P, "0.46369", 60, [100.0, 200.0], "1e-3", "2.5", "2e-4", kappa_c=500)
    >>> mass = sam_time_series(P, "0.46369", 60, [100.0, 200.0], "1e-3", "2.5", "2e-4", kappa_c=500,
    ...                        what="mass")
    >>> bool(np.all(mass > rail)), rail.ok                    # the spring is compressed
    (True, True)
    """
    params = check_params(params)
    require_damped(params, "sam_time_series")
    a_, qr, wts = _grid(a, q_max, dq)
    rtol = check_rtol(rtol)
    kc = contact_stiffness(kappa_c)
    what = _check_what(what)
    t = np.asarray(taus, dtype=float)
    if not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ValueError("taus must be finite and >= 0")
    eM = float(positive(eta_M, "eta_M"))
    eC = float(positive(eta_C, "eta_C"))
    q = qr - 1j * a_
    K = _flexibility_values(params, alpha, q, method)
    kcf = None if kc is None else float(kc)
    W = _transform_from_k(K, q, eM, eC, kcf, what)
    flat = t.ravel()
    out, rounding = _inverse(W, qr, wts, a_, flat, chunk)
    tau_max = float(flat.max()) if flat.size else 0.0
    # the size of the response: the series itself, or its static value 4 ηC K(0, 0)/π (+ 2ηC/κc)
    K0 = complex(_k00(params, alpha))
    static = 4 * eC * K0.real / math.pi + (2 * eC / kcf if kcf is not None and what == "mass" else 0.0)
    w_scale = max(float(np.max(np.abs(out))) if out.size else 0.0, abs(static))
    tail = 1.0
    if kcf is not None and what == "rail":  # W = (K/K_c) Z and Z has the rigid tail
        top = qr >= qr[-1] / 2
        tail = float(np.max(np.abs(K[top] / (K[top] + np.pi / (2 * kcf)))))
    err_round = float(np.max(rounding)) / max(w_scale, 1e-300) if flat.size else 0.0
    acc = sam_accuracy(params, alpha, eta_M, tau_max, a_, float(qr[-1]), float(qr[1] - qr[0]), rtol, w_scale,
                       eta_C=eta_C, tail_factor=tail, rounding=err_round)
    probe = _causality_probe(W, qr, wts, a_, tau_max, chunk)
    err_causal = float(np.max(np.abs(probe))) / max(w_scale, 1e-300)
    # at τ < 0 the quadrature's own errors remain: the tail (oscillatory, not amplified) and the first alias
    allowed = max(rtol, 3 * acc["error_truncation"] / acc["tail_amplification"], 3 * min(acc["error_alias"], 1.0))
    msgs = list(acc["messages"])
    if err_causal > allowed:
        msgs.append(f"the series is {err_causal:.2g} of its size at τ < 0, where the response is zero: a pole "
                    f"of the transform lies right of the contour, i.e. the motion grows faster than e^(aτ) with "
                    f"a = {a_:g}, and the growing mode is missing; use an abscissa a above the growth rate "
                    f"−Im q_M (contact_growth_rates gives it)")
    for msg in msgs:
        warnings.warn(f"sam_time_series: {msg}", AccuracyWarning, stacklevel=2)
    return SamTimeSeries(out.reshape(t.shape), params=params, alpha=to_fraction(alpha, "alpha"),
                         eta_M=to_fraction(eta_M, "eta_M"), tau=t.copy(), kappa_c=kc, what=what, a=a_,
                         q_max=float(qr[-1]), dq=float(qr[1] - qr[0]), eta_C=to_fraction(eta_C, "eta_C"),
                         rtol=rtol, error_alias=acc["error_alias"], error_truncation=acc["error_truncation"],
                         error_causality=err_causal, error_rounding=err_round, dq_needed=acc["dq_needed"],
                         q_max_needed=acc["q_max_needed"], w_scale=w_scale, ok=not msgs)


def _k00(params, alpha):
    from trackstab_exact.equivalent_flexibility import flexibility
    return flexibility(params, float(to_fraction(alpha, "alpha")), 0.0)


def _final_value(params, alpha, eta_C, kc: Fraction | None, what: str) -> float:
    """The long-time value of a stable motion: 4 ηC K(0, 0)/π (+ 2ηC/κc for the mass)."""
    eC = float(to_fraction(eta_C, "eta_C"))
    fv = 4 * eC * complex(_k00(params, alpha)).real / math.pi
    return fv + (2 * eC / float(kc) if kc is not None and what == "mass" else 0.0)


@dataclass(frozen=True)
class SamConvergence(TableMixin):
    """Convergence table of :func:`sam_time_series` in (a, q_max, dq) (Sec. 5.5 checks)."""

    taus: np.ndarray = field(repr=False)
    rows: tuple
    final_value: float
    kappa_c: Fraction | None = None
    what: str = "rail"

    guarantee: ClassVar[str] = ("convergence check: RMS differences between the series of several "
                                "(a, q_max, dq); no bound")

    @property
    def table_title(self) -> str:  # type: ignore[override]
        contact = "" if self.kappa_c is None else f" (κc = {short_text(self.kappa_c)}, {self.what})"
        return f"semi-analytical series{contact}: convergence in a, q_max, dq"

    def table_rows(self) -> list[dict]:
        return [dict(r) for r in self.rows]


def sam_convergence(params, alpha, eta_M, taus, settings, *, reference=0, eta_C=1, kappa_c=None,
                    what: str = "rail", method: str = "residue") -> SamConvergence:
    """Run :func:`sam_time_series` for each (a, q_max, dq) in ``settings``; tabulate w̃(0, 0),
    the last value, and the RMS difference (relative to the RMS of the reference series) to
    the series of ``settings[reference]`` — the paper's checks of Sec. 5.5.

    ``kappa_c`` and ``what`` select the series as in :func:`sam_time_series` (columns ``z(0)``,
    ``z(last)`` for the mass).
    ``final_value`` is the long-time value of a stable motion: 4 ηC K(0, 0)/π for the rail,
    plus 2ηC/κc for the mass on a spring.

    Examples
    --------
    Halving dq changes the rail's series under Fig. 20's mass (Case 3, damping 0.01,
    α = 0.46369, ηM = 60) by a few 1e-6 of its size:

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case3").with_damping("0.01")
    >>> c = sam_convergence(P, "0.46369", 60, [100.0, 200.0], [("1e-2", "2.5", "5e-3"), ("1e-2", "2.5", "2.5e-3")])
    >>> [r["points"] for r in c.rows], [round(r["w(last)"], 3) for r in c.rows], 0 < c.rows[1]["rms_diff_rel"] < 1e-5
    ([501, 1001], [17.11, 17.11], True)
    """
    t = np.asarray(taus, dtype=float).ravel()
    if not settings:
        raise ValueError("settings must list at least one (a, q_max, dq)")
    kc = contact_stiffness(kappa_c)
    what = _check_what(what)
    tt = np.concatenate([[0.0], t])
    series = [sam_time_series(params, alpha, eta_M, tt, a, qm, d, eta_C=eta_C, kappa_c=kc, what=what,
                              method=method)
              for a, qm, d in settings]
    ref = series[reference][1:]
    rms_ref = float(np.sqrt(np.mean(ref ** 2)))
    fv = _final_value(params, alpha, eta_C, kc, what)
    rows = []
    col = "z" if what == "mass" else "w"
    for (a, qm, d), s in zip(settings, series):
        qmf, df = float(to_fraction(qm, "q_max")), float(to_fraction(d, "dq"))
        rows.append({"a": float(to_fraction(a, "a")), "q_max": qmf, "dq": df, "points": int(round(qmf / df)) + 1,
                     f"{col}(0)": float(s[0]), f"{col}(last)": float(s[-1]),
                     "rms_diff_rel": float(np.sqrt(np.mean((s[1:] - ref) ** 2)) / rms_ref)})
    return SamConvergence(taus=t, rows=tuple(rows), final_value=fv, kappa_c=kc, what=what)
