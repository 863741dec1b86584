"""Exact algebra of d3st = F(p̄, ᾱ): polynomials in x = p̄ whose coefficients lie in ℚ[ᾱ].

A polynomial in x is a list ``A`` of ``flint.fmpq_poly`` (in ᾱ), ``A[j]`` the coefficient of
x^j.  Pseudo-remainders, primitive parts and a gcd over the number field ℚ[t]/(g) are what the
elimination of :mod:`.system` needs (Sec. 3.3; the undamped table is the generated
``F_undamped``).
"""

from __future__ import annotations

import math
from fractions import Fraction

import flint

from trackstab_exact import _generated as gen
from trackstab_exact.core.numbers import fraction_to_fmpq
from trackstab_exact.core.polyroots import horner, to_fmpz_poly
from trackstab_exact.params import TrackParams

__all__ = ["F_rows", "x_derivative", "primitive", "prem", "poly_x_at", "to_fmpz_poly", "arb_poly",
           "eval_x", "field_gcd"]


def F_rows(params: TrackParams) -> list:
    """F(p̄, ᾱ) as rows j (power of p̄) of fmpq_poly in ᾱ (generated ``F_undamped``).

    >>> from trackstab_exact import TrackParams
    >>> [row.degree() for row in F_rows(TrackParams.preset("case1"))]
    [0, 1, 2, 3, 2]
    """
    table = gen.F_undamped(*params.as_tuple())
    return [flint.fmpq_poly([fraction_to_fmpq(Fraction(c)) for c in row]) for row in table]


def trim(A: list) -> list:
    A = list(A)
    while A and A[-1].is_zero():
        A.pop()
    return A


def x_derivative(A: list) -> list:
    """∂/∂x of a polynomial in x."""
    return trim([A[j] * j for j in range(1, len(A))])


def primitive(A: list) -> list:
    """Divide a polynomial in x with fmpq_poly coefficients by its rational content."""
    A = trim(A)
    if not A:
        return A
    den = 1
    for c in A:
        den = math.lcm(den, int(c.denom()))
    Z = [to_fmpz_poly(c * den) for c in A]
    g = 0
    for z in Z:
        if not z.is_zero():
            g = math.gcd(g, int(z.content()))
    return [flint.fmpq_poly(z) / g for z in Z]


def prem(A: list, B: list) -> list:
    """Pseudo-remainder of A by B in x (coefficients in ℚ[ᾱ]): lc(B)^(m−n+1) A mod B."""
    A, B = trim(A), trim(B)
    n = len(B) - 1
    b = B[-1]
    e = len(A) - n
    R = list(A)
    while len(R) - 1 >= n and R:
        s = len(R) - 1 - n
        lead = R[-1]
        R = [c * b for c in R]
        for i, bc in enumerate(B):
            R[s + i] = R[s + i] - lead * bc
        R.pop()
        R = trim(R)
        e -= 1
    if e > 0:
        R = [c * b ** e for c in R]
    return trim(R)


def poly_x_at(A: list, a0: flint.fmpq) -> flint.fmpq_poly:
    """Specialize a polynomial in x with coefficients in ℚ[ᾱ] at a rational ᾱ."""
    return flint.fmpq_poly([c(a0) for c in A]) if A else flint.fmpq_poly([])


def arb_poly(q: flint.fmpq_poly) -> flint.arb_poly:
    """The ball polynomial of an exact rational one (at the current working precision)."""
    return flint.arb_poly([flint.arb(c) for c in q.coeffs()])


def eval_x(A: list, x, a):
    """Σ_j A[j](a) x^j with balls (a, x arb)."""
    if not A:
        return flint.arb(0)
    return horner([arb_poly(c)(a) for c in A], x)


# ---- Euclid over the number field K = ℚ[t]/(g) (fallback for non-generic factors)
def _kinv(u: flint.fmpq_poly, g: flint.fmpq_poly) -> flint.fmpq_poly:
    d, s, _ = u.xgcd(g)
    if d.is_zero() or d.degree() != 0:  # pragma: no cover - g irreducible, u ≠ 0 mod g
        raise ArithmeticError("element not invertible modulo an irreducible factor")
    return s / d


def _krem(A: list, B: list, g) -> list:
    A = trim([c % g for c in A])
    inv = _kinv(B[-1], g)
    while len(A) >= len(B):
        f = (A[-1] * inv) % g
        s = len(A) - len(B)
        for i, b in enumerate(B):
            A[s + i] = (A[s + i] - f * b) % g
        A.pop()
        A = trim(A)
    return A


def field_gcd(A: list, B: list, g) -> list:
    """Monic gcd of A, B in K[x], K = ℚ[t]/(g) (g irreducible)."""
    A = trim([c % g for c in A])
    B = trim([c % g for c in B])
    while B:
        A, B = B, _krem(A, B, g)
    inv = _kinv(A[-1], g)
    return [(c * inv) % g for c in A]
