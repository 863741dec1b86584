"""Exact pseudocritical candidates (beyond the paper): complex roots of the resonance resultant.

The complex roots ᾱ of the resonance resultant Res_p̄(F, ∂F/∂p̄) (the exact route of
:mod:`trackstab_exact.resonance`) with Re ᾱ > 0 are the complex stationary points of the
dispersion curves α_k(p) = ϖ_k(p)/p (∂_p d3st = 0 ⇔ dα/dp = 0 on d3st = 0).  Undamped and
ηs = 0 (ηN = 0) the resultant is even in ᾱ and has degree 10, so #resonances + 2 × #complex
pairs with Re ᾱ > 0 = 5: exactly the "missing" critical velocities.  For ηs > 0 the degree is
12; the two extra roots are the conjugate pair born at ᾱ = 0 for ηs → 0 that follows the
ballast-shear asymptote α∞ = √(ηs/μb); it is identified by continuation in ηs and not a
pseudocritical candidate.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import ClassVar
from fractions import Fraction

import flint
import mpmath
import numpy as np

from trackstab_exact import _generated as gen
from trackstab_exact.core.checks import check_digits
from trackstab_exact.guards import check_params
from trackstab_exact.core.numbers import acb_mid_mpc
from trackstab_exact.core.precision import bits_for_digits
from trackstab_exact.params import TrackParams
from trackstab_exact.resonance import complex_double_roots

__all__ = ["PseudocriticalCandidate", "pseudocritical_candidates", "WINDOW_FACTOR"]

#: half-width of a candidate's window in units of |Im α|
WINDOW_FACTOR = 3


@dataclass(frozen=True)
class PseudocriticalCandidate:
    """A complex stationary point of the dispersion curves near the real α axis (beyond the paper).

    Attributes
    ----------
    alpha : mpmath.mpc
        α = √ᾱ (principal, Re α > 0, Im α > 0 representative of a conjugate pair), ᾱ a complex
        root of Res_p̄(d3st, ∂d3st/∂p̄) (undamped).
    p : mpmath.mpc
        The double root p of d3st at that ᾱ (Re p > 0).
    window : (float, float)
        ``Re α ∓ 3 |Im α|``: where the extremes of the sweep that it explains are expected.
    """

    alpha: mpmath.mpc
    p: mpmath.mpc
    window: tuple

    guarantee: ClassVar[str] = ("none: midpoints of Arb root enclosures at bits_for_digits(digits + 5), "
                                "rounded without checking that the radius supports digits")

    @property
    def alpha_re(self) -> float:
        return float(self.alpha.real)

    @property
    def alpha_im(self) -> float:
        return float(self.alpha.imag)


def _shear_resultant(params: TrackParams):
    """Res_p̄(F, ∂F/∂p̄) as a polynomial in (ᾱ, s = ηs) (fmpq_mpoly in x, a, s; undamped)."""
    ctx = flint.fmpq_mpoly_ctx.get(("x", "a", "s"), "lex")
    x, a, s = ctx.gens()
    vals = [flint.fmpq(v.numerator, v.denominator) for v in params.undamped_copy().as_tuple()]
    vals[4] = s
    F = gen.F_undamped(*vals)
    Fm = ctx.from_dict({})
    for j, row in enumerate(F):
        for k, c in enumerate(row):
            if hasattr(c, "derivative") or c != 0:
                Fm = Fm + c * x ** j * a ** k
    return Fm.resultant(Fm.derivative("x"), "x")


@dataclass(frozen=True)
class _ShearFamily:
    """The resultant's roots ᾱ at ηs·t without the factors ᾱ and μb ᾱ − ηs t (float)."""

    Rs: object
    eta_s: Fraction
    mu_b: Fraction

    def __call__(self, t: Fraction) -> np.ndarray:
        st = self.eta_s * t
        sv = flint.fmpq(st.numerator, st.denominator)
        d = self.Rs.subs({"s": sv}).to_dict()
        deg = max(e[1] for e in d)
        cs = [flint.fmpq(0)] * (deg + 1)
        for e, v in d.items():
            cs[e[1]] = v
        R = flint.fmpq_poly(cs)
        # drop ᾱ = 0 and the leading-coefficient line μb ᾱ = ηs t exactly (no double roots there)
        xa = flint.fmpq_poly([0, 1])
        while R(0) == 0:
            R = R // xa
        line = flint.fmpq_poly([-sv, flint.fmpq(self.mu_b.numerator, self.mu_b.denominator)])
        while st != 0 and (R % line).is_zero():
            R = R // line
        c = np.array([float(v) for v in R.coeffs()])
        return np.roots(c[::-1] / np.abs(c).max())


def _asymptote_pair(params: TrackParams) -> list:
    """The two roots ᾱ of the ballast-shear pair, by continuation in ηs ([] if ηs = 0).

    For ηs > 0 the resultant has two roots more than for ηs = 0; followed along ηs·t, t → 0,
    they tend to ᾱ = 0 (like t ηs/μb), all others to the ηs = 0 roots.
    """
    if params.eta_s == 0:
        return []
    roots = _ShearFamily(_shear_resultant(params), params.eta_s, params.mu_b)
    es, mu_b = params.eta_s, params.mu_b
    # start where the extra pair is tiny (|ᾱ| ~ ηs t/μb) and the others are near the ηs = 0 roots
    base = np.abs(roots(Fraction(0)))
    scale = float(base[base > 0].min()) if np.any(base > 0) else 1.0
    t = Fraction(1)
    while float(es * t / mu_b) > 1e-7 * scale:
        t /= 2
    if t < Fraction(1, 2 ** 40):
        raise RuntimeError("pseudocritical_candidates: ηs/μb too large for the continuation start")
    r = roots(t)
    extra = r[np.abs(r) < 1e-3 * scale]
    if extra.size != 2:
        raise RuntimeError(f"pseudocritical_candidates: expected two extra roots near ᾱ = 0 for small ηs, "
                           f"found {extra.size}")
    return [_follow(roots, complex(e), t) for e in extra]


_AMBIGUOUS = ("pseudocritical_candidates: the ηs continuation of the shear-asymptote pair "
              "is ambiguous (it meets another root)")


def _snap(v: Fraction, t: Fraction) -> Fraction:
    """v on a dyadic grid above t, at most 1 (exact arithmetic stays small)."""
    return min(Fraction(1), max(Fraction(math.ceil(v * 2 ** 48), 2 ** 48), t + Fraction(1, 2 ** 48)))


def _follow(roots, cur: complex, t: Fraction) -> complex:
    """Follow one root of ``roots(t)`` from t up to 1 (secant predictor in log t, first step
    ∝ t; the step is halved while the nearest root is not clearly the nearest)."""
    prev = None
    step = Fraction(8)
    while t < 1:
        tn = _snap(t * step, t)
        for _depth in range(30):
            nxt = roots(tn)
            if prev is None:
                pred = cur * float(tn / t)
            else:
                lt, ltn = math.log(t), math.log(tn)
                pred = cur + (cur - prev[1]) * (ltn - lt) / (lt - prev[0])
            dist = np.abs(nxt - pred)
            i = int(np.argmin(dist))
            d = np.sort(dist)
            if d[0] < 0.25 * d[1]:
                break
            tn = _snap((t + tn) / 2, t)
        else:
            raise RuntimeError(_AMBIGUOUS)
        ratio = tn / t
        if ratio < 1 + Fraction(1, 2 ** 20):
            raise RuntimeError(_AMBIGUOUS)
        step = min(Fraction(8), ratio * ratio) if _depth == 0 else ratio
        prev = (math.log(t), cur)
        cur, t = complex(nxt[i]), tn
    return cur


def _candidate(r, pb) -> PseudocriticalCandidate:
    """α = √ᾱ and p = √p̄ (Re p > 0) from the balls ᾱ, p̄, with the window Re α ∓ 3|Im α|."""
    a = mpmath.sqrt(acb_mid_mpc(r))
    p = mpmath.sqrt(acb_mid_mpc(pb))
    if p.real < 0:
        p = -p
    w = WINDOW_FACTOR * abs(float(a.imag))
    return PseudocriticalCandidate(+a, +p, (float(a.real) - w, float(a.real) + w))


def pseudocritical_candidates(params: TrackParams, *, digits: int = 15) -> list:
    """Exact pseudocritical candidates: complex roots of the resonance resultant (beyond the paper).

    The resonances of the moving force are the real double roots (α, p) of the undamped
    d3st (Sec. 3.3); their α are the real positive roots ᾱ of R(ᾱ) = Res_p̄(F, ∂F/∂p̄)
    (:mod:`trackstab_exact.resonance`).  The *complex* roots with Re ᾱ > 0 are complex
    stationary points of α_k(p) (dα/dp = −∂_p d3st/∂_α d3st = 0): near-misses of a resonance.
    Each one is listed with its window Re α ∓ 3|Im α| where the steady-state extremes it
    produces lie (tested against :func:`parametric_sweep` on the paper's cases).  For ηs > 0 the
    pair that follows the ballast-shear asymptote √(ηs/μb) (identified by continuation in
    ηs) is excluded: it is not seen in the beam deflection.

    Parameters
    ----------
    params : TrackParams
        μs, μb, κp, κb, ηs, ηN (damping ignored).
    digits : int
        Digits of α and p (Arb enclosures of the roots at the matching precision).

    Returns
    -------
    list of PseudocriticalCandidate, sorted by Re α.

    Examples
    --------
    Case 2 has one critical velocity (CV3); the two missing ones are the candidates near the
    paper's PCV1 = 0.149 and PCV2 = 0.599 (Table 3; the sweep's extremes lie near them):

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case2")                 # μs = 6, μb = 35, κp = 30, κb = 7, undamped
    >>> [round(c.alpha_re, 4) for c in pseudocritical_candidates(P)]
    [0.1488, 0.5911]
    """
    params = check_params(params).undamped_copy()
    check_digits(digits)
    # the roots to the digits shown in mpmath below (digits + 5)
    roots = complex_double_roots(params, bits_for_digits(digits + 5))
    try:
        skip = _asymptote_pair(params)
    except RuntimeError as err:
        warnings.warn(f"{err}; no root is excluded as the shear-asymptote pair", UserWarning, stacklevel=2)
        skip = []
    out = []
    with mpmath.workdps(digits + 5):
        for root in roots:
            r, pb = root.alpha_sq, root.p_sq
            if r.imag.contains(0) or not (r.imag > 0):
                continue
            if not (r.real > 0):
                continue
            rc = complex(r.mid())
            if any(abs(rc - z) <= 1e-6 * abs(z) for z in skip):
                continue
            out.append(_candidate(r, pb))
    out.sort(key=lambda c: c.alpha_re)
    return out
