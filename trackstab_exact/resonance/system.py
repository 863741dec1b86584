"""The exact resonance system of one parameter set: where the double roots of d3st come from.

:func:`resonance_system` eliminates p̄ from F = ∂F/∂p̄ = 0 (an exact resultant in ℚ[ᾱ],
factored over ℤ) and says, per factor g of the resultant, how p̄ follows from a root ᾱ of g
(Sec. 3.3; package docstring):

* :class:`GenericSource` — p̄ = −v(ᾱ)/u(ᾱ) from the last pseudo-remainder u p̄ + v;
* :class:`FieldSource` — p̄ = −G₀(ᾱ) from the monic gcd x + G₀ of F and ∂F/∂p̄ over ℚ[ᾱ]/(g);
* :class:`RationalSource` — a rational ᾱ on a leading-coefficient line μb ᾱ = ηs, where the
  double roots p̄ are the roots of the exact gcd G.

Everything here is exact and independent of the working precision; :func:`real_double_roots`
and :func:`complex_double_roots` turn it into balls.

>>> from trackstab_exact import TrackParams
>>> S = resonance_system(TrackParams.preset("case1"))
>>> [f.role for f in S.factors]
['alpha=0 (leading coefficient)', 'generic']
>>> len(complex_double_roots(TrackParams.preset("case1"), 128))
10
"""

from __future__ import annotations

from dataclasses import dataclass

import flint

from trackstab_exact.core.precision import PrecisionNotReached, workprec
from trackstab_exact.core.polyroots import horner, positive_real_roots, to_fmpz_poly
from trackstab_exact.errors import DegenerateResonanceError
from trackstab_exact.params import TrackParams
from trackstab_exact.resonance.algebra import F_rows, arb_poly, field_gcd, poly_x_at, prem, primitive, x_derivative

__all__ = ["ResonanceSystem", "FactorInfo", "GenericSource", "FieldSource", "RationalSource", "DoubleRoot",
           "resonance_system", "real_double_roots", "complex_double_roots", "positive_real_roots"]


@dataclass(frozen=True)
class GenericSource:
    """Factor ``g`` of the resultant; at a root ᾱ of g, p̄ = −v(ᾱ)/u(ᾱ)."""

    g: flint.fmpq_poly
    u: flint.fmpq_poly
    v: flint.fmpq_poly


@dataclass(frozen=True)
class FieldSource:
    """Factor ``g``; ``G`` the monic gcd (list of coefficients in ℚ[ᾱ]/(g)), p̄ = −G[0](ᾱ)."""

    g: flint.fmpq_poly
    G: list


@dataclass(frozen=True)
class RationalSource:
    """A rational ᾱ = ``r`` on a leading-coefficient line; the double roots p̄ are the roots of G."""

    r: flint.fmpq
    G: flint.fmpq_poly


@dataclass(frozen=True)
class FactorInfo:
    """One factor of the resultant: its degree, multiplicity and what it contributes."""

    degree: int
    multiplicity: int
    role: str


@dataclass(frozen=True)
class DoubleRoot:
    """A double root (ᾱ, p̄) = (α², p²) of d3st as balls (arb for real, acb for complex)."""

    alpha_sq: object
    p_sq: object


@dataclass(frozen=True, eq=False)
class ResonanceSystem:
    """Exact data of one parameter set (everything independent of the working precision).

    ``X``, ``dX``, ``ddX``: F, ∂F/∂p̄, ∂²F/∂p̄² as lists (power of p̄) of fmpq_poly in ᾱ;
    ``sources``: where the double roots come from; ``factors``: one :class:`FactorInfo` per
    factor of the resultant.
    """

    params: TrackParams
    X: list
    dX: list
    ddX: list
    sources: tuple
    factors: tuple


def _eliminant(X: list, dX: list) -> flint.fmpq_poly:
    """Res_p̄(F, ∂F/∂p̄) as a polynomial in ᾱ (exact)."""
    ctx = flint.fmpq_mpoly_ctx.get(("x", "a"), "lex")
    terms = {(j, k): v for j, c in enumerate(X) for k, v in enumerate(c.coeffs()) if v != 0}
    Fm = ctx.from_dict(terms)
    d = Fm.resultant(Fm.derivative("x"), "x").to_dict()
    if not d:
        raise DegenerateResonanceError(
            "the resultant of d3st and ∂d3st/∂p̄ vanishes identically (d3st has a repeated factor)",
            {"params": None})
    coeffs = [flint.fmpq(0)] * (max(k[1] for k in d) + 1)
    for (_, k), c in d.items():
        coeffs[k] = c
    return flint.fmpq_poly(coeffs)


def _remainder_chain(X: list, dX: list) -> list:
    """Pseudo-remainder sequence F, F', R1, … down to degree ≤ 1 in p̄ (primitive parts)."""
    chain = [X, dX]
    while len(chain[-1]) - 1 > 1:
        nxt = primitive(prem(chain[-2], chain[-1]))
        if not nxt:
            break
        chain.append(nxt)
    return chain


def _leading_line(X, dX, g, e):
    """A factor dividing the leading coefficient in p̄: a source only if the exact gcd says so."""
    r = -g.coeffs()[0]
    G = poly_x_at(X, r).gcd(poly_x_at(dX, r))
    info = FactorInfo(1, e, "leading coefficient" + (" + double root" if G.degree() > 0 else ""))
    return info, (RationalSource(r, G) if G.degree() > 0 and r > 0 else None)


def resonance_system(params: TrackParams, *, force_field_gcd: bool = False) -> ResonanceSystem:
    """The exact :class:`ResonanceSystem` of ``params`` (damping ignored).

    ``force_field_gcd`` takes the number-field route for every factor (a test of that path).
    """
    X = F_rows(params)
    dX = x_derivative(X)
    _, facs = _eliminant(X, dX).factor()
    lc = X[-1] if not X[-1].is_zero() else None
    chain = _remainder_chain(X, dX)
    last = chain[-1]
    generic_ok = len(last) == 2 and not force_field_gcd
    sources, info = [], []
    for g, e in facs:
        g = g / g.leading_coefficient()
        if g.degree() == 1 and g.coeffs()[0] == 0:
            info.append(FactorInfo(1, e, "alpha=0 (leading coefficient)"))
        elif lc is not None and (lc % g).is_zero():
            fi, src = _leading_line(X, dX, g, e)
            info.append(fi)
            sources += [src] if src is not None else []
        elif generic_ok and e == 1 and all(not (el[-1] % g).is_zero() for el in chain[1:]):
            info.append(FactorInfo(g.degree(), e, "generic"))
            sources.append(GenericSource(g, last[1], last[0]))
        else:
            G = field_gcd(X, dX, g)
            info.append(FactorInfo(g.degree(), e, f"number-field gcd of degree {len(G) - 1}"))
            if len(G) > 1:
                sources.append(FieldSource(g, G))
    return ResonanceSystem(params, X, dX, x_derivative(dX), tuple(sources), tuple(info))


def _keep_positive(a0, x0, out: list) -> None:
    if x0 > 0:
        out.append(DoubleRoot(a0, x0))
    elif not x0 < 0:
        raise PrecisionNotReached(reason="sign of p̄")


def _generic_real(src: GenericSource, out: list) -> None:
    up, vp = arb_poly(src.u), arb_poly(src.v)
    for a0 in positive_real_roots(src.g):
        uu = up(a0)
        if uu.contains(0):
            raise PrecisionNotReached(reason="p̄ denominator")
        _keep_positive(a0, -vp(a0) / uu, out)


def _field_real(src: FieldSource, params, out: list) -> None:
    if len(src.G) > 2:
        raise DegenerateResonanceError(
            "two double roots of d3st share one α, or d3st has a triple root: non-generic parameters",
            {"params": str(params), "gcd_degree": len(src.G) - 1})
    c0 = arb_poly(src.G[0])
    for a0 in positive_real_roots(src.g):
        _keep_positive(a0, -c0(a0), out)


def _rational_real(src: RationalSource, params, out: list) -> None:
    if src.G.gcd(src.G.derivative()).degree() > 0:
        raise DegenerateResonanceError(
            "d3st has a triple root at α = √(ηs/μb): non-generic parameters", {"params": str(params)})
    a0 = flint.arb(src.r)
    out.extend(DoubleRoot(a0, x0) for x0 in positive_real_roots(src.G))


def real_double_roots(S: ResonanceSystem) -> list:
    """All double roots with ᾱ > 0, p̄ > 0 as arb balls at the current working precision.

    Raises :class:`~trackstab_exact.errors.PrecisionNotReached` where a sign is undecided and
    :class:`~trackstab_exact.errors.DegenerateResonanceError` for non-generic parameters.
    """
    out = []
    for src in S.sources:
        if isinstance(src, GenericSource):
            _generic_real(src, out)
        elif isinstance(src, FieldSource):
            _field_real(src, S.params, out)
        else:
            _rational_real(src, S.params, out)
    return out


def _ball_coeffs(q: flint.fmpq_poly) -> list:
    return [flint.acb(c) for c in q.coeffs()] or [flint.acb(0)]


def complex_double_roots(params: TrackParams, bits: int) -> list:
    """Every complex root ᾱ of the generic and number-field factors of the resonance resultant
    (the factors ᾱ and μb ᾱ − ηs excluded) with its double root p̄(ᾱ), as acb balls at ``bits``.

    The real positive ones with p̄ > 0 are the resonances; the complex ones with Re ᾱ > 0 are the
    pseudocritical candidates of :func:`trackstab_exact.pseudocritical_candidates`.
    Returns a list of :class:`DoubleRoot`.
    """
    S = resonance_system(params)
    out = []
    with workprec(bits):
        for src in S.sources:
            if isinstance(src, RationalSource):
                continue
            num, den = ((src.v, src.u) if isinstance(src, GenericSource) else (src.G[0], flint.fmpq_poly([1])))
            for r, _m in to_fmpz_poly(src.g).complex_roots():
                out.append(DoubleRoot(r, -horner(_ball_coeffs(num), r) / horner(_ball_coeffs(den), r)))
    return out
