"""The modal route to the critical velocities (Sec. 3.4, Eqs. 67–71) and the dispersion branches.

The three branches ϖ_k(p)² are the roots of the cubic det(S(p) − ϖ²M) (Eq. 68, generated
``modal_cubic``); α_k(p) = ϖ_k(p)/p; the stationary points of α_k over p > 0 are found by a
float scan and refined in mpmath; local minima are critical velocities (CV), local maxima false
critical velocities (FCV).  It shares no algebra with the exact route beyond the generated
coefficients, so the tests use it as the cross-check.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np

from trackstab_exact import _generated as gen
from trackstab_exact.core.checks import check_digits
from trackstab_exact.guards import check_params
from trackstab_exact.core.polyroots import companion_roots, derivative_coeffs, horner, horner_derivs, newton_polish
from trackstab_exact.params import TrackParams
from trackstab_exact.resonance.table import Resonance, ResonanceTable, check_resonance_structure

__all__ = ["branch_squares", "dispersion_branches", "alpha_branches", "modal_critical_velocities"]


def _coeffs_last(cs, shape) -> np.ndarray:
    """Generated coefficients (a list, ascending) as one float array, coefficients last."""
    return np.stack([np.broadcast_to(np.asarray(c, dtype=float), shape) for c in cs], axis=-1)


def branch_squares(params: TrackParams, p, *, newton: int = 2) -> np.ndarray:
    """λ_k(p) = ϖ_k(p)², k = 1, 2, 3 (ascending, last axis), the roots of the cubic
    det(S(p) − λM) (Eq. 68, generated ``modal_cubic``) in float.

    Batched companion eigenvalues and ``newton`` Newton steps on the real parts
    (:mod:`trackstab_exact.core.polyroots`); the roots are real (the package docstring).

    >>> from trackstab_exact import TrackParams
    >>> lam = branch_squares(TrackParams.preset("case1"), [0.0, 1.0])
    >>> lam.shape, bool((lam[:, 0] < lam[:, 1]).all())
    ((2, 3), True)
    """
    p = np.asarray(p, dtype=float)
    E = _coeffs_last(gen.modal_cubic(p, *params.as_tuple(float)), p.shape)
    lam = companion_roots(E).real
    if newton:
        lam = newton_polish(E, lam, newton).roots.real
    return np.sort(lam, axis=-1)


def _modal_float(params: TrackParams, p: np.ndarray):
    """λ_k(p) = ϖ_k(p)² (sorted, shape (n, 3)) and dλ_k/dp by implicit differentiation
    (generated ``modal_cubic_dp``)."""
    p = np.asarray(p, dtype=float)
    lam = branch_squares(params, p)
    E = _coeffs_last(gen.modal_cubic(p, *params.as_tuple(float)), p.shape)
    Ed = _coeffs_last(gen.modal_cubic_dp(p, *params.as_tuple(float)), p.shape)
    return lam, -horner(Ed, lam) / horner(derivative_coeffs(E), lam)


def dispersion_branches(params: TrackParams, p) -> np.ndarray:
    """ϖ_k(p) for k = 1, 2, 3 (columns, ascending), from det(S(p) − ϖ²M) = 0 (Eqs. 67–68).

    Float evaluation for plotting and scans; NaN where ϖ_k² < 0 (beyond the buckling limit).

    Examples
    --------
    The three branches ω(p) of Case 4 at the wave numbers p = 0.5 and 1 (rows: p):

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> dispersion_branches(P, [0.5, 1.0]).round(6)
    array([[0.157872, 0.243066, 0.339048],
           [0.193646, 0.338472, 0.53035 ]])
    """
    params = check_params(params, stable=False)
    lam, _ = _modal_float(params, np.asarray(p, dtype=float))
    with np.errstate(invalid="ignore"):
        return np.where(lam >= 0, np.sqrt(np.abs(lam)), np.nan)


def alpha_branches(params: TrackParams, p) -> np.ndarray:
    """α_k(p) = ϖ_k(p)/p (Sec. 3.4): the velocity ratio at which the force excites ϖ_k at p.

    Examples
    --------
    The phase-velocity ratios α = ω/p of the same branches (Fig. 5's curves):

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> alpha_branches(P, [0.5, 1.0]).round(6)
    array([[0.315744, 0.486133, 0.678096],
           [0.193646, 0.338472, 0.53035 ]])
    """
    p = np.asarray(p, dtype=float)
    return dispersion_branches(params, p) / p[..., None]


def _p_window(params: TrackParams) -> tuple[float, float]:
    """A p-range holding every stationary point of α_k (scales of the cubic; generous margins)."""
    P = params.as_tuple(lambda f: mpmath.mpf(f.numerator) / f.denominator)
    with mpmath.workdps(30):
        e = gen.modal_cubic(mpmath.mpf(0), *P)
        lam0 = sorted(float(mpmath.re(r)) for r in mpmath.polyroots([mpmath.mpf(c) for c in e[::-1]],
                                                                       maxsteps=200, extraprec=100))
    lo, hi = lam0[0], lam0[-1]
    mu_b, eta_s, eta_N = float(params.mu_b), float(params.eta_s), abs(float(params.eta_N))
    scales = [(4 * lo) ** 0.25, (4 * hi) ** 0.25, 1.0]
    if eta_N > 0:
        scales.append(2 * eta_N ** 0.5)
    if eta_s > 0:
        scales += [math.sqrt(lo * mu_b / eta_s), math.sqrt(hi * mu_b / eta_s), 2 * math.sqrt(eta_s / mu_b)]
    return min(scales) / 100.0, max(scales) * 100.0


class _ModalMP:
    """mpmath evaluation (at the current mp precision) of λ_k(p) and of
    H(p) = p ∂E/∂p + 2λ ∂E/∂λ at λ = λ_k(p), which vanishes exactly where dα_k/dp = 0
    (H = −(∂E/∂λ)(p λ_k' − 2 λ_k), and ∂E/∂λ ≠ 0 on a simple root)."""

    def __init__(self, params: TrackParams, k: int):
        self.params, self.k = params, k
        self._P = {}

    def P(self):
        prec = mpmath.mp.prec
        if prec not in self._P:
            self._P[prec] = self.params.as_tuple(lambda f: mpmath.mpf(f.numerator) / f.denominator)
        return self._P[prec]

    def lam(self, p):
        k = self.k
        e = gen.modal_cubic(p, *self.P())
        lamf, _ = _modal_float(self.params, np.array([float(p)]))
        seed = mpmath.mpf(float(lamf[0, k - 1]))
        lam = seed
        for _ in range(100):
            E, El = horner_derivs(list(e), lam)
            step = E / El
            lam -= step
            if abs(step) <= abs(lam) * mpmath.eps * 8:
                break
        if not abs(lam - seed) <= 1e-6 * abs(seed) + 1e-300:
            # Newton left the k-th root (very close branches): take all roots, sorted
            roots = sorted(mpmath.re(r) for r in mpmath.polyroots(e[::-1], maxsteps=200, extraprec=200))
            lam = roots[k - 1]
        return lam, e

    def H(self, p):
        lam, e = self.lam(p)
        Ep = horner(list(gen.modal_cubic_dp(p, *self.P())), lam)
        _, El = horner_derivs(list(e), lam)
        return p * Ep + 2 * lam * El


def _split_dip(ev: _ModalMP, a: float, b: float, iters: int = 90):
    """Golden-section search for the extremum of H on [a, b] towards zero (mpmath, 40 digits).

    Returns a point c in (a, b) where H has the opposite sign to H(a) (so [a, c] and [c, b]
    each bracket one stationary point), or None if the dip does not cross zero."""
    with mpmath.workdps(40):
        A, B = mpmath.mpf(a), mpmath.mpf(b)
        s = 1 if ev.H(A) > 0 else -1
        if (ev.H(B) > 0) != (s > 0):
            return None
        phi = (mpmath.sqrt(5) - 1) / 2
        x1, x2 = B - phi * (B - A), A + phi * (B - A)
        f1, f2 = s * ev.H(x1), s * ev.H(x2)
        for _ in range(iters):
            if f1 < 0:
                return x1
            if f2 < 0:
                return x2
            if f1 < f2:
                B, x2, f2 = x2, x1, f1
                x1 = B - phi * (B - A)
                f1 = s * ev.H(x1)
            else:
                A, x1, f1 = x1, x2, f2
                x2 = A + phi * (B - A)
                f2 = s * ev.H(x2)
            if B - A <= abs(B) * mpmath.mpf(10) ** -30:
                break
        return None


def _modal_brackets(params: TrackParams, n_grid: int):
    """Brackets (k, a, b, kind) of the stationary points of α_k on a log grid in p.

    Sign changes of g_k = p λ_k' − 2λ_k (∝ dα_k/dp) on the grid, plus near misses: a local
    extremum of g_k whose parabolic vertex nearly reaches zero is searched in mpmath for a
    sign change (a close min–max pair inside one grid cell)."""
    p_lo, p_hi = _p_window(params)
    p = np.geomspace(p_lo, p_hi, n_grid)
    lam, dlam = _modal_float(params, p)
    g = p[:, None] * dlam - 2 * lam
    out = []
    for k in range(3):
        gk, lk = g[:, k], lam[:, k]
        ok = lk > 0
        sg = np.sign(gk)
        for i in range(len(p) - 1):
            if ok[i] and ok[i + 1] and sg[i] != sg[i + 1] and sg[i] != 0:
                out.append((k + 1, p[i], p[i + 1], "CV" if sg[i] < 0 else "FCV"))
        ev = None
        for i in range(1, len(p) - 1):
            if not (ok[i - 1] and ok[i] and ok[i + 1]) or not (sg[i - 1] == sg[i] == sg[i + 1]):
                continue
            y0, y1, y2 = abs(gk[i - 1]), abs(gk[i]), abs(gk[i + 1])
            if not (y1 < y0 and y1 < y2):
                continue
            # vertex of the parabola through the three points (uniform in log p)
            curv = y0 - 2 * y1 + y2
            vertex = y1 - (y2 - y0) ** 2 / (8 * curv) if curv > 0 else y1
            if vertex > 0.05 * max(y0, y2):
                continue
            ev = ev or _ModalMP(params, k + 1)
            c = _split_dip(ev, p[i - 1], p[i + 1])
            if c is not None:
                first = "CV" if sg[i] < 0 else "FCV"
                second = "FCV" if first == "CV" else "CV"
                out.append((k + 1, p[i - 1], c, first))
                out.append((k + 1, c, p[i + 1], second))
    return out


def _illinois(f, a, b, rtol, maxiter: int = 2000):
    """Bracketed root of f in [a, b] (Illinois variant of regula falsi), relative tolerance rtol."""
    fa, fb = f(a), f(b)
    if fa == 0:
        return a
    if fb == 0:
        return b
    if (fa > 0) == (fb > 0):
        raise ArithmeticError(
            "modal route: a bracket of a stationary point lost its sign change at higher precision "
            "(a CV/FCV pair closer than the modal scan can resolve); use critical_velocities, "
            "which certifies such pairs")
    side = 0
    for _ in range(maxiter):
        c = (a * fb - b * fa) / (fb - fa)
        fc = f(c)
        if fc == 0:
            return c
        if (fc > 0) == (fb > 0):
            b, fb = c, fc
            if side == -1:
                fa /= 2
            side = -1
        else:
            a, fa = c, fc
            if side == +1:
                fb /= 2
            side = +1
        if abs(b - a) <= rtol * abs(c):
            return (a + b) / 2
    raise ArithmeticError("modal refinement did not converge")  # pragma: no cover


def _modal_refine(params: TrackParams, k: int, a, b, digits: int):
    """Refine a stationary point of α_k in [a, b] with mpmath: returns (alpha, p) as mpf."""
    ev = _ModalMP(params, k)
    with mpmath.workdps(digits + 15):
        p0 = _illinois(ev.H, mpmath.mpf(a), mpmath.mpf(b), mpmath.mpf(10) ** (-(digits + 10)))
        lam, _ = ev.lam(p0)
        alpha = mpmath.sqrt(lam) / p0
    with mpmath.workdps(digits):
        return +alpha, +p0


def modal_critical_velocities(params: TrackParams, digits: int = 30, *, n_grid: int = 3000) -> ResonanceTable:
    """Critical velocities from the finite-beam modal picture (Sec. 3.4, Eqs. 67–71).

    The branches ϖ_k(p)² are the roots of the cubic det(S(p) − ϖ²M) (generated
    ``modal_cubic``); α_k(p) = ϖ_k(p)/p; its stationary points (p ϖ_k' = ϖ_k, Eq. 71, with
    ϖ_k' from ``modal_cubic_dp`` by implicit differentiation) are located on a log grid of
    ``n_grid`` points in p (near-miss dips are refined) and refined with mpmath at
    ``digits + 15`` digits.  Local minima are CV, maxima FCV.  Damping is ignored.

    Independent of :func:`critical_velocities` (no resultant); the result is not certified —
    it is the cross-check.  Raises like :func:`critical_velocities`.

    Examples
    --------
    The modal route agrees with the exact one (:func:`critical_velocities`) on Case 4's three
    critical velocities:

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> modal = modal_critical_velocities(P, 15, n_grid=300)
    >>> [(r.label, round(float(r.alpha), 10)) for r in modal.resonances]
    [('CV2', 0.4369501801), ('FCV', 0.4415837877), ('CV3', 0.4559357936)]
    """
    params = check_params(params)
    digits = check_digits(digits)
    res = []
    for k, a, b, kind in _modal_brackets(params, int(n_grid)):
        alpha, p = _modal_refine(params, k, a, b, digits)
        res.append(Resonance(alpha, p, kind, k))
    res.sort(key=lambda r: r.alpha)
    # drop duplicates (a refined near miss can coincide with a grid sign change)
    uniq = []
    for r in res:
        if uniq and uniq[-1].branch == r.branch and abs(uniq[-1].p - r.p) <= abs(r.p) * mpmath.mpf(10) ** (5 - digits):
            continue
        uniq.append(r)
    check_resonance_structure(uniq, params, "modal")
    return ResonanceTable(params, tuple(uniq), digits, "modal", mpmath.libmp.dps_to_prec(digits + 15))
