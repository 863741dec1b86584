"""Coefficient tables of H and R: h_j(α, q̄), r_j(α, q̄) as polynomials in q̄ (Eqs. 87, 90, App. A).

The generated functions ``h`` and ``r`` are evaluated once per (params, α) on an exact
polynomial number type in q̄ (:class:`QPoly`), so that no formula is typed here; the result is
a float table per coefficient, evaluated at many q̄ at once.  Coefficient order is ascending
throughout (the order of :mod:`trackstab_exact.core.polyroots`): ``T[..., k]`` multiplies q̄^k,
and the λ-coefficients of H and R are stored from λ^0 up.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from trackstab_exact import _generated as gen
from trackstab_exact.core.polyroots import derivative_coeffs, horner
from trackstab_exact.params import TrackParams
from trackstab_exact.core.caches import memoized

__all__ = ["QPoly", "GreenModel", "green_model"]


class QPoly:
    """Exact polynomial in q̄ (list of Fractions, ascending): the number type that turns the
    generated h_j(α, q̄), r_j(α, q̄) into coefficient tables (no formula is typed here)."""

    __slots__ = ("c",)

    def __init__(self, c):
        self.c = list(c)

    @staticmethod
    def _co(x):
        return x if isinstance(x, QPoly) else QPoly([x])

    def __add__(self, o):
        o = self._co(o)
        n = max(len(self.c), len(o.c))
        a = self.c + [0] * (n - len(self.c))
        b = o.c + [0] * (n - len(o.c))
        return QPoly([x + y for x, y in zip(a, b)])

    __radd__ = __add__

    def __neg__(self):
        return QPoly([-x for x in self.c])

    def __sub__(self, o):
        return self + (-self._co(o))

    def __rsub__(self, o):
        return self._co(o) + (-self)

    def __mul__(self, o):
        o = self._co(o)
        out = [0] * (len(self.c) + len(o.c) - 1)
        for i, x in enumerate(self.c):
            if x:
                for j, y in enumerate(o.c):
                    out[i + j] += x * y
        return QPoly(out)

    __rmul__ = __mul__

    def __pow__(self, k):
        out = QPoly([1])
        for _ in range(int(k)):
            out = out * self
        return out

    def is_zero(self) -> bool:
        return all(v == 0 for v in self.c)


def _table(entries) -> np.ndarray:
    """(number of polynomials, degree+1) float table, ascending powers of q̄ per row."""
    polys = [e.c if isinstance(e, QPoly) else [e] for e in entries]
    d = max(len(p) for p in polys)
    T = np.zeros((len(polys), d))
    for i, p in enumerate(polys):
        T[i, :len(p)] = [float(v) for v in p]
    return T


def _is_zero(e) -> bool:
    return e.is_zero() if isinstance(e, QPoly) else e == 0


@dataclass(frozen=True)
class GreenModel:
    """h_j(α, q̄) and r_j(α, q̄) as exact polynomials in q̄ (float tables), for one (params, α).

    ``h(qbar)`` is the (len(qbar), degree+1) array of the coefficients of H in λ (ascending:
    column k multiplies λ^k), ``h_q`` their q̄-derivatives, ``r`` those of R.
    """

    H: np.ndarray        # (n+1, dq+1): row k = the coefficient of λ^k as a polynomial in q̄
    dH: np.ndarray       # ∂/∂q̄ of the rows of H
    R: np.ndarray        # (5, dr+1)
    degree: int          # degree of H in λ (8, or 7 where μb α² = ηs)

    @staticmethod
    def _evalq(T, qbar):
        """(len(qbar), rows of T): every row polynomial of T at every q̄."""
        return np.ascontiguousarray(horner(T, np.asarray(qbar, dtype=complex)[None, :]).T)

    def h(self, qbar):
        return self._evalq(self.H, qbar)

    def h_q(self, qbar):
        return self._evalq(self.dH, qbar)

    def r(self, qbar):
        return self._evalq(self.R, qbar)


@memoized("green.model: coefficient tables of H and R", maxsize=64)
def green_model(params: TrackParams, alpha: Fraction) -> GreenModel:
    """The coefficient tables of H and R for one (params, α) (cached)."""
    x = QPoly([Fraction(0), Fraction(1)])
    hh = gen.h(alpha, x, *params.as_tuple())
    rr = gen.r(alpha, x, *params.as_tuple())
    degree = 8
    if _is_zero(hh[0]):
        hh = hh[1:]
        degree = 7
        if _is_zero(hh[0]):
            raise ValueError("the degree of H in λ dropped by two (alpha too small?)")
    H = _table(hh[::-1])
    dH = derivative_coeffs(H) if H.shape[1] > 1 else np.zeros((H.shape[0], 1))
    return GreenModel(H=H, dH=dH, R=_table(rr[::-1]), degree=degree)
