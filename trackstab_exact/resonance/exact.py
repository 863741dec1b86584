"""The exact route to the critical velocities of a moving force (Sec. 3.3; package docstring).

Resultant, certified real roots and labels come from :mod:`.system`; here the working precision is
raised (:func:`~trackstab_exact.core.precision.escalate`) until every α and p is certified to
the requested digits, every kind and branch is decided and all α-enclosures are disjoint.
"""

from __future__ import annotations

import math
from fractions import Fraction

import flint
import mpmath

from trackstab_exact import _generated as gen
from trackstab_exact.core.checks import check_digits, check_params
from trackstab_exact.core.numbers import arb_fraction_bounds, fraction_to_fmpq
from trackstab_exact.core.precision import (GUARD_BITS, PRECISION_CAP, PrecisionNotReached, bits_for_digits,
                                            escalate, precision_cap)
from trackstab_exact.params import TrackParams
from trackstab_exact.resonance.algebra import F_rows, eval_x
from trackstab_exact.resonance.system import (ResonanceSystem, positive_real_roots, real_double_roots,
                                              resonance_system)
from trackstab_exact.resonance.table import Resonance, ResonanceTable, check_resonance_structure

__all__ = ["critical_velocities", "static_stability_limit_ok"]


def _cap(digits: int, max_prec, maxprec) -> int:
    if max_prec is not None and maxprec is not None and int(max_prec) != int(maxprec):
        raise ValueError(f"give max_prec or maxprec, not both (got {max_prec} and {maxprec})")
    cap = max_prec if max_prec is not None else maxprec
    return precision_cap(digits) if cap is None else int(cap)


def critical_velocities(params: TrackParams, digits: int = 30, *, max_prec: int | None = None,
                        maxprec: int | None = None, _force_field_gcd: bool = False) -> ResonanceTable:
    """Exact critical velocities of a moving force: the double real roots of d3st (Sec. 3.3).

    Damping in ``params`` is ignored: the resonances are those of the undamped steady state
    (ηp = ηb = ηf = 0), as in the paper.  ηs ≥ 0 and any ηN below the static buckling limit
    are supported.

    Parameters
    ----------
    params : TrackParams
        μs, μb, κp, κb, ηs, ηN are used exactly (rationals).
    digits : int
        Significant decimal digits of every α and p; each is the true value correctly rounded
        (half-even) to ``digits`` digits, certified by an Arb enclosure.
    max_prec, maxprec : int, optional
        Cap on the working precision in bits (default
        :func:`~trackstab_exact.core.precision.precision_cap` ``(digits)`` =
        max(8192, 64·digits + 4096)); ``maxprec`` is the package-wide spelling, ``max_prec``
        this function's original one (give one of them).

    Returns
    -------
    ResonanceTable
        1, 3 or 5 :class:`Resonance` pairs sorted by α, alternating CV, FCV, CV, …

    Raises
    ------
    ValueError
        Bad arguments, or ηN above the static buckling limit (no steady state);
        :class:`~trackstab_exact.errors.PrecisionCapReached` (also a ``RuntimeError``) when the
        cap is reached before every number is certified.
    ResonanceCountError
        The algebra found a count other than 1, 3, 5 or a non-alternating sequence (with
        ``details``); :class:`DegenerateResonanceError` for non-generic parameters (triple
        root, two resonances at one α).

    Notes
    -----
    Route (module docstring): F(p̄, ᾱ) = d3st from the generated ``F_undamped``;
    Res_p̄(F, ∂F/∂p̄) ∈ ℚ[ᾱ] factored over ℤ; the factors ᾱ and μb ᾱ − ηs (leading coefficient
    in p̄) are tested by an exact gcd; the others give ᾱ as certified real roots (Arb) and p̄
    from the linear pseudo-remainder u(ᾱ) p̄ + v(ᾱ) (exact coefficients; the factor is checked
    to keep every leading coefficient non-zero, else an exact gcd over ℚ[ᾱ]/(g) is used).
    The precision is raised until every sign, the branch ordering and the decimal rounding
    are decided and all α-enclosures are pairwise disjoint, so close pairs (an FCV and the
    next CV equal to 8 digits or more) are separated and ordered correctly.

    >>> from trackstab_exact import TrackParams
    >>> t = critical_velocities(TrackParams.preset("case1"), 12)
    >>> [r.label for r in t]
    ['CV1', 'FCV', 'CV2', 'FCV', 'CV3']
    """
    params = check_params(params)
    digits = check_digits(digits)
    S = resonance_system(params, force_field_gcd=_force_field_gcd)
    table = escalate(lambda bits: _attempt(S, digits, bits), digits, start_bits=bits_for_digits(digits) + 48,
                     cap=_cap(digits, max_prec, maxprec), what="critical_velocities", hint=f"for {params}")
    check_resonance_structure(table.resonances, params, "exact")
    return table


def _attempt(S: ResonanceSystem, digits: int, bits: int) -> ResonanceTable:
    """The resonances at the current working precision (or PrecisionNotReached)."""
    P_arb = S.params.as_tuple(lambda f: flint.arb(fraction_to_fmpq(f)))
    items = []
    for root in real_double_roots(S):
        alpha, p = root.alpha_sq.sqrt(), root.p_sq.sqrt()
        ca, cp = _certified_decimal(alpha, digits), _certified_decimal(p, digits)
        if ca is None or cp is None:
            raise PrecisionNotReached(reason="decimal rounding")
        k, kind = _label(S, P_arb, root.alpha_sq, root.p_sq)
        lo, hi = arb_fraction_bounds(alpha)
        items.append(((lo + hi) / 2, alpha, Resonance(ca[0], cp[0], kind, k, ca[1], cp[1])))
    items.sort(key=lambda t: t[0])
    for (_, a, _), (_, b, _) in zip(items, items[1:]):
        if not a < b:
            raise PrecisionNotReached(reason="separating close α")
    return ResonanceTable(S.params, tuple(r for _, _, r in items), digits, "exact", bits)


def _label(S: ResonanceSystem, P_arb: tuple, a0, x0) -> tuple[int, str]:
    """(branch k, kind) at a resonance from the modal cubic and the sign of ∂²F/∂p̄²."""
    p = x0.sqrt()
    e0, e1, e2, e3 = (flint.arb(c) if not isinstance(c, flint.arb) else c
                      for c in gen.modal_cubic(p, *P_arb))
    lam = a0 * x0
    # deflate E(λ) = (λ − λ*) q(λ): q = e3 λ² + b λ + c
    b = e2 + e3 * lam
    c = e1 + e2 * lam + e3 * lam * lam
    disc = b * b - 4 * e3 * c
    if not disc > 0:
        raise PrecisionNotReached(reason="modal discriminant")
    sq = disc.sqrt()
    mus = ((-b + sq) / (2 * e3), (-b - sq) / (2 * e3))
    below = 0
    for mu in mus:
        if mu < lam:
            below += 1
        elif not mu > lam:
            raise PrecisionNotReached(reason="branch ordering")
    k = 1 + below
    fxx = eval_x(S.ddX, x0, a0)
    if fxx.contains(0):
        raise PrecisionNotReached(reason="curvature sign")
    s = 1 if fxx > 0 else -1
    kind = "CV" if s == (-1) ** (3 - k) else "FCV"
    return k, kind


def _round_sig(v: Fraction, digits: int) -> tuple[int, int]:
    """(n, e) with v ≈ n·10^e rounded half-even, 10^(digits−1) ≤ n < 10^digits (v > 0)."""
    # a first guess of ⌊log10 v⌋ from the bit lengths (no str(): Python refuses to print ints of
    # more than 4300 digits), corrected by the two loops below
    e10 = int((v.numerator.bit_length() - v.denominator.bit_length()) * math.log10(2))
    while Fraction(10) ** e10 > v:
        e10 -= 1
    while Fraction(10) ** (e10 + 1) <= v:
        e10 += 1
    sh = digits - 1 - e10
    n = round(v * Fraction(10) ** sh)
    if n >= 10 ** digits:
        n //= 10
        sh -= 1
        n = round(v * Fraction(10) ** sh)
    return n, -sh


def _decimal_to_mpf(n: int, e: int, bits: int) -> mpmath.mpf:
    """n·10^e rounded to nearest at ``bits`` bits, as ``mpmath.mpf("{n}e{e}")`` would give it,
    but without the decimal string (Python refuses int↔str conversions beyond 4300 digits)."""
    if e >= 0:
        raw = mpmath.libmp.from_int(n * 10 ** e, bits, "n")
    else:
        raw = mpmath.libmp.from_rational(n, 10 ** -e, bits, "n")
    with mpmath.workprec(bits):
        return mpmath.mpf(raw)


def _certified_decimal(x: flint.arb, digits: int):
    """(mpf, err) of x correctly rounded to ``digits`` significant digits, or None if the ball
    straddles a rounding boundary (then more precision is needed).

    The mpf is the decimal at ``digits·log2(10) + 10`` bits; ``err`` bounds |x − mpf| for every
    x in the ball (it includes that binary rounding)."""
    lo, hi = arb_fraction_bounds(x)
    if lo <= 0:
        return None
    nl, el = _round_sig(lo, digits)
    nh, eh = _round_sig(hi, digits)
    if (nl, el) != (nh, eh):
        return None
    bits = bits_for_digits(digits) - GUARD_BITS + 10
    val = _decimal_to_mpf(nl, el, bits)
    man, exp = val.man_exp
    vf = Fraction(int(man)) * Fraction(2) ** int(exp)   # the binary value actually returned
    err = max(hi - vf, vf - lo)
    with mpmath.workprec(64):
        err_m = mpmath.mpf(err.numerator) / err.denominator * (1 + mpmath.mpf(2) ** -50)
    return val, err_m


def static_stability_limit_ok(params: TrackParams) -> bool:
    """True when det S(p) > 0 for every p ≥ 0, i.e. all three branches ϖ_k(p)² > 0 (Eq. 67).

    False when the axial compression ηN exceeds the static buckling limit of the beam on its
    foundation for some wavenumber (the moving-force problem then has no meaning).

    Examples
    --------
    Case 4 is statically stable; an axial compression ηN = 1, beyond the buckling load (≈ 0.15) of
    its beam on the foundation, is not:

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> static_stability_limit_ok(P), static_stability_limit_ok(P.with_(eta_N=1))
    (True, False)
    """
    params = check_params(params, stable=False)
    X = F_rows(params)
    e0 = flint.fmpq_poly([c.coeffs()[0] if not c.is_zero() else 0 for c in X])  # F(p̄, 0) = det S
    if e0.degree() <= 0:
        return True
    sqf = e0 / e0.gcd(e0.derivative())
    # 0 is never a root (det S(0) = 4κpκb), so 64 bits decide at once in practice
    return escalate(lambda bits: not positive_real_roots(sqf), None, start_bits=64, cap=PRECISION_CAP,
                    what="static_stability_limit_ok")
