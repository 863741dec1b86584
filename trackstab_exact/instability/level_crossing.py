"""Crossings of a level ηM by the instability lines: F(α, q) = π − 2ηM q² K(0, q; α) = 0.

At fixed ηM a mass-induced frequency crosses the real q-axis exactly where the complex equation

    F(α, q) = π − 2 ηM q² K(0, q; α) = 0          (Eqs. 41–43 with q real, Sec. 3.2)

holds for real (α, q): two real equations (Re F = Im F = 0) in two real unknowns, so the
crossings are isolated points.  They are the ends of the α-intervals of instability.

* :func:`level_newton_float` — Newton in (α, q) with single-point float values of K
  (:func:`~trackstab_exact.equivalent_flexibility.flexibility_point`, error-bounded, escalating to balls).
* :func:`certify_level_crossing` — Newton in ball arithmetic at raised precision, then an
  interval-Newton (Krawczyk) test on a box X around the approximation:

      𝒦(X) = x̃ − Y F(x̃) + (I − Y J(X)) (X − x̃) ⊂ int X

  with J(X) the Jacobian of (Re F, Im F) over the whole box (ball values of K, ∂K/∂q, ∂K/∂α
  valid on X, :func:`~trackstab_exact.equivalent_flexibility.flexibility_box`) and Y ≈ J(x̃)⁻¹.  Then X
  holds exactly one zero of F (Krawczyk's theorem), and it lies in 𝒦(X) ∩ X: the α-radius of
  that box is a proven error bound.  The same balls decide the direction in which the root
  crosses: dq_M/dα = −F_α/F_q, and N (the number of frequencies with Im q_M < 0, counted with
  the mirror root −conj q_M) grows by 2 with α when Im(dq_M/dα) < 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import flint

from trackstab_exact.core.checks import DIGITS_CAP, check_digits
from trackstab_exact.core.numbers import arb_mid_fraction as _arb_to_fraction
from trackstab_exact.core.numbers import arb_mid_mpf
from trackstab_exact.core.precision import bits_for_digits as _bits
from trackstab_exact.core.numbers import fraction_to_fmpq as _fmpq
from trackstab_exact.core.precision import workprec
from trackstab_exact.errors import CrossingNotCertified

from .problem import RIGID, problem_for

__all__ = ["LevelCrossing", "certify_level_crossing", "level_newton_float",
           "CrossingNotCertified"]

#: digits beyond the requested ones at which the crossing is computed and certified
_EXTRA_DIGITS = 15


@dataclass(frozen=True)
class LevelCrossing:
    """A certified crossing of the level ηM at (α, q) (result of :func:`certify_level_crossing`).

    Attributes
    ----------
    alpha, q : mpmath.mpf
        Midpoints of the certified enclosure.
    alpha_err, q_err : float
        Proven bounds of ``|α − alpha|`` and ``|q − q_true|`` (radii of the Krawczyk box, rounded up).
    dN : int
        Change of the number of unstable frequencies N when α increases through the crossing
        (+2: a root enters the lower half plane; −2: it leaves), decided in ball arithmetic.
    guarantee : str
        What was proved, and how (a Krawczyk certificate, kind "certified" in docs/precision.md;
        the text, copied into :attr:`MassCriticalVelocity.certificate`, starts with "certified: Krawczyk").
    """

    alpha: object
    q: object
    alpha_err: float
    q_err: float
    dN: int
    guarantee: str


def _F_and_J(eta2, qa, K, Kq, Ka, problem):
    """F = π − ηM' q² E and its complex partials (ηM' = 2ηM, E the effective flexibility of
    ``problem``: K + c for a rigid mass on a contact c) from balls of the evaluated K."""
    E, Eq, Ea = problem.effective_ball(qa, K, Kq, Ka)
    F = flint.arb.pi() - eta2 * qa * qa * E
    Fq = -eta2 * (2 * qa * E + qa * qa * Eq)
    Fa = -eta2 * qa * qa * Ea
    return F, Fq, Fa


def level_newton_float(params, eta_M, alpha, q, *, iters=40, rtol=1e-12, problem=RIGID):
    """Newton on F(α, q) = π − 2ηM q² E(α, q) = 0 in the real unknowns (α, q), with
    single-point values of K whose relative error is below ``rtol``; E is the effective
    flexibility of ``problem`` (K + π/(2κc) for a rigid mass on a contact spring, r(q)(K + c)
    for an oscillator, :mod:`~trackstab_exact.instability.problem`).

    Stops at the resolution of the float coordinates, or where the steps stop shrinking (the
    noise level of K) once they are below 1e-9 relative: a start for the ball Newton of
    :func:`certify_level_crossing`, which proves the digits.  Returns (α, q) as floats, or None
    if Newton leaves α > 0, q > 0 or does not settle.

    Examples
    --------
    The float start of that certification:

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> a, q = level_newton_float(P, 15, 0.56, 0.11)
    >>> round(a, 10), round(q, 10)
    (0.5667752761, 0.1099380357)
    """
    e = float(eta_M)
    a, q = float(alpha), float(q)
    seeds = None
    prev = math.inf
    rel = math.inf
    for _ in range(iters):
        v = problem.scan_problem.point(params, a, q, rtol=rtol, seeds=seeds)
        seeds = v.poles
        Kc, Eq, Ea = problem.effective(q, v.K, v.Kq, v.Ka)
        F = math.pi - 2 * e * q * q * Kc
        Fq = -2 * e * (2 * q * Kc + q * q * Eq)
        Fa = -2 * e * q * q * Ea
        det = Fa.real * Fq.imag - Fq.real * Fa.imag
        if det == 0 or not math.isfinite(det):
            return None
        da = (-F.real * Fq.imag + Fq.real * F.imag) / det
        dq = (-Fa.real * F.imag + Fa.imag * F.real) / det
        rel = max(abs(da) / a, abs(dq) / q)
        if rel > 0.5 * prev and prev <= 1e-9:  # stagnation at the noise level of K
            return a, q
        a, q = a + da, q + dq
        if not (a > 0 and q > 0):
            return None
        if abs(da) <= 4 * math.ulp(a) and abs(dq) <= 4 * math.ulp(q):
            return a, q
        prev = rel
    return (a, q) if rel <= 1e-9 else None


def _ball_newton(params, eta_M: Fraction, a: Fraction, q: Fraction, wd: int, problem):
    """Newton in ball arithmetic at ``wd`` digits; returns exact (α, q) and the last step."""
    tol = Fraction(1, 10 ** (wd - 5))
    eta2 = 2 * flint.arb(_fmpq(eta_M))
    last = math.inf
    for _ in range(60):
        K, Kq, Ka = problem.scan_problem.ball(params, a, q, digits=wd, derivative="both")
        qa = flint.acb(flint.arb(_fmpq(q)))
        F, Fq, Fa = _F_and_J(eta2, qa, K, Kq, Ka, problem)
        det = Fa.real * Fq.imag - Fq.real * Fa.imag
        da = (-F.real * Fq.imag + Fq.real * F.imag) / det
        dq = (-Fa.real * F.imag + Fa.imag * F.real) / det
        an = _arb_to_fraction(flint.arb(_fmpq(a)) + da)
        qn = _arb_to_fraction(flint.arb(_fmpq(q)) + dq)
        if an <= 0 or qn <= 0:
            raise CrossingNotCertified(f"ball Newton left α > 0, q > 0 from (α, q) ≈ ({float(a)}, {float(q)})")
        last = max(abs(an - a) / abs(an), abs(qn - q) / abs(qn))
        a, q = an, qn
        if last <= tol:
            return a, q, last
    raise CrossingNotCertified(f"ball Newton did not converge near (α, q) ≈ ({float(a)}, {float(q)})")


def _krawczyk(params, eta2, a: Fraction, q: Fraction, Fx, rel, prec, problem):
    """The Krawczyk image of X = (a, q)(1 ± rel) (arbs), or None if J(X) cannot be enclosed."""
    ra, rq = abs(a) * rel, abs(q) * rel
    Xa = flint.arb(_fmpq(a), float(ra))
    Xq = flint.arb(_fmpq(q), float(rq))
    box = problem.scan_problem.box(params, Xa, flint.acb(Xq), prec=prec)
    if box is None:
        return None
    K, Kq, Ka = box
    _F, Fq, Fa = _F_and_J(eta2, flint.acb(Xq), K, Kq, Ka, problem)
    J = [[Fa.real, Fq.real], [Fa.imag, Fq.imag]]
    m = [[float(x.mid()) for x in row] for row in J]
    det = m[0][0] * m[1][1] - m[0][1] * m[1][0]
    if det == 0 or not math.isfinite(det):
        return None
    Y = [[flint.arb(m[1][1] / det), flint.arb(-m[0][1] / det)],
         [flint.arb(-m[1][0] / det), flint.arb(m[0][0] / det)]]
    F = [Fx.real, Fx.imag]
    x = [flint.arb(_fmpq(a)), flint.arb(_fmpq(q))]
    d = [Xa - x[0], Xq - x[1]]
    out = []
    for i in range(2):
        acc = x[i] - (Y[i][0] * F[0] + Y[i][1] * F[1])
        for k in range(2):
            c = (1 if i == k else 0) - (Y[i][0] * J[0][k] + Y[i][1] * J[1][k])
            acc += c * d[k]
        out.append(acc)
    return (Xa, Xq), out, (Fa, Fq)


def _equation_text(problem) -> str:
    """The characteristic function the certificate is about, as text."""
    if problem.kind != "rigid":
        return f"π den − 2 q² num (K(0, q; α) + c) of the {problem.describe()} (divided by den)"
    return "π − 2ηM q²K(0, q; α)" if problem.contact.rigid else "π − 2ηM q²(K(0, q; α) + π/(2κc))"


def _box_exponents(wd: int):
    """Relative box radii 10^-e tried by the Krawczyk test, smallest first: from just above the
    working precision (10^-(wd-3); the image of a box shrinks with the square of its size, so
    the smallest box that still holds the zero is the likeliest to pass, and where q ≪ α the
    q-side of a larger box is too thin for the α-error that leaks into it) up to 10^-4."""
    return range(wd - 3, 3, -2)


def certify_level_crossing(params, eta_M, alpha, q, *, digits=15, kappa_c=None) -> LevelCrossing:
    """Prove that F(α, q) = π − 2ηM q² (K(0, q; α) + c) has exactly one zero near (alpha, q) and
    enclose it (ball Newton at digits + 15, then a Krawczyk test in (α, q) on boxes of growing
    size, :func:`_box_exponents`; see the module docstring).  c = π/(2κc) is the compliance of
    a contact spring ``kappa_c`` (None: rigid contact, c = 0), enclosed in balls as well.
    ``eta_M`` may be a vehicle (:class:`~trackstab_exact.TwoMassOscillator`): then K is its
    effective flexibility Q = r(q)(K + c) and ηM its static mass
    (:mod:`~trackstab_exact.instability.problem`).

    Raises
    ------
    CrossingNotCertified
        When no box could be proved (the level is tangent to the branch there, or Newton fails).
    ValueError
        ``digits`` is not an integer in 1 … 4985 (the work runs at ``digits + 15``, and
        :func:`~trackstab_exact.equivalent_flexibility.flexibility` accepts at most 5000).

    Examples
    --------
    The crossing of the level ηM = 15 near (α, q) ≈ (0.56678, 0.10994) of Case 4 at damping
    0.01, certified to 12 digits; N grows by 2 across it:

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> c = certify_level_crossing(P, 15, 0.56678, 0.10994, digits=12)
    >>> round(float(c.alpha), 12), round(float(c.q), 12), c.dN, c.alpha_err < 1e-12
    (0.566775276142, 0.109938035675, 2, True)
    """
    digits = check_digits(digits, cap=DIGITS_CAP - _EXTRA_DIGITS)
    problem = problem_for(eta_M, kappa_c)
    eta = problem.level
    wd = digits + _EXTRA_DIGITS
    prec = _bits(wd) + 32
    with workprec(prec):
        a, qx, _step = _ball_newton(params, eta, Fraction(alpha), Fraction(q), wd, problem)
    with workprec(prec):
        eta2 = 2 * flint.arb(_fmpq(eta))
        K = problem.scan_problem.ball(params, a, qx, digits=wd)
        qa = flint.acb(flint.arb(_fmpq(qx)))
        Fx = flint.arb.pi() - eta2 * qa ** 2 * problem.effective_ball(qa, K)[0]
        for e in _box_exponents(wd):
            rel = Fraction(1, 10 ** e)
            res = _krawczyk(params, eta2, a, qx, Fx, rel, prec, problem)
            if res is None:
                continue
            (Xa, Xq), (Ka_, Kq_), (Fa, Fq) = res
            inside = (Ka_.lower() > Xa.lower() and Ka_.upper() < Xa.upper()
                      and Kq_.lower() > Xq.lower() and Kq_.upper() < Xq.upper())
            if not inside:
                continue
            slope = (-Fa / Fq).imag
            if not (slope > 0 or slope < 0):
                raise CrossingNotCertified(
                    f"the crossing at α ≈ {float(a):.15g} is certified but its direction is not decided")
            dN = 2 if slope < 0 else -2
            am, qm = arb_mid_mpf(Ka_, exact=True), arb_mid_mpf(Kq_, exact=True)
            return LevelCrossing(am, qm, float(Ka_.rad()) * (1 + 1e-12), float(Kq_.rad()) * (1 + 1e-12), dN,
                                 "certified: Krawczyk (interval Newton) in (α, q): exactly one zero of "
                                 + _equation_text(problem)
                                 + " in the box; ball arithmetic (python-flint)")
    raise CrossingNotCertified(
        f"Krawczyk test failed near α ≈ {float(a):.15g}, q ≈ {float(qx):.15g} (ηM = {float(eta)}): "
        "the level may be tangent to the instability line there")
