"""The polynomials of K for one parameter set: exact and float tables of d3, d2 and their
derivatives in (q, α), per-α coefficient caches (the model every evaluator reads)."""

from __future__ import annotations

import dataclasses
from fractions import Fraction
import functools
import math

from flint import acb
from flint import acb_poly
from flint import arb
from flint import fmpq
import flint
import numpy as np

from trackstab_exact import _generated as gen
from trackstab_exact.core.numbers import fraction_to_fmpq as _fmpq
from trackstab_exact.params import TrackParams

from trackstab_exact.core.precision import EPS64, EPS_LONGDOUBLE, HAVE_LONGDOUBLE, workprec
from trackstab_exact.core.caches import memoized, register


#: the float tiers' machine epsilons and whether longdouble is a tier (core/precision's constants)
EPS, EPS_LD, HAVE_LD = EPS64, EPS_LONGDOUBLE, HAVE_LONGDOUBLE




POLY_NAMES = ("d3", "d2", "d3_dq", "d2_dq", "d3_dalpha", "d2_dalpha")


def _alpha_key(alpha):
    """The cache key of an exact α: (numerator, denominator) of a Fraction (hashed much faster
    than the Fraction), any other number as itself."""
    return (alpha.numerator, alpha.denominator) if type(alpha) is Fraction else alpha


def _to_real_dtype(x, dtype):
    """An fmpq correctly rounded (to ~1 ulp) to a numpy float type (float64 or longdouble)."""
    if x == 0:
        return dtype(0)
    if dtype is np.float64 or dtype is float:
        return int(x.p) / int(x.q)  # int / int is correctly rounded
    with workprec(192):
        return dtype(arb(x).str(26, radius=False))


def _dd_low(x, hi: float) -> float:
    """The exact remainder x − hi of an fmpq x and its float64 rounding hi, rounded to float64."""
    r = x - fmpq(*hi.as_integer_ratio())
    return int(r.p) / int(r.q) if r != 0 else 0.0


def _to_complex_dtype(re, im, dtype):
    if np.dtype(dtype) == np.dtype(complex):
        return complex(_to_real_dtype(re, float), _to_real_dtype(im, float))
    v = np.zeros((), dtype=np.clongdouble)
    v.real = _to_real_dtype(re, np.longdouble)
    v.imag = _to_real_dtype(im, np.longdouble)
    return v[()]


def _mpoly_to_table(entry, ctx):
    """An mpoly in (q, a, i, t) (or a constant) → dict {(iq, ja): [re, im]} of fmpq, i reduced."""
    out = {}
    if not hasattr(entry, "terms"):
        v = fmpq(entry) if not isinstance(entry, fmpq) else entry
        if v != 0:
            out[(0, 0)] = [v, fmpq(0)]
        return out
    for exps, c in entry.terms():
        eq, ea, ei = exps[0], exps[1], exps[2]
        if exps[3] != 0:
            raise AssertionError("t left in a table entry")
        # i^ei = 1, i, -1, -i
        r = ei % 4
        sign = -1 if r in (2, 3) else 1
        slot = 1 if r in (1, 3) else 0
        cell = out.setdefault((eq, ea), [fmpq(0), fmpq(0)])
        cell[slot] += sign * c
    return {k: v for k, v in out.items() if v[0] != 0 or v[1] != 0}


class Model:
    """Exact coefficient tables of d3, d2 and derivatives as polynomials in (p; q, α)."""

    def __init__(self, params: TrackParams):
        self.params = params
        ctx = flint.fmpq_mpoly_ctx.get(("q", "a", "i", "t"), "lex")
        q, a, i, t = ctx.gens()
        P = list(params.as_tuple(_fmpq))
        self.tables = {}
        for name in POLY_NAMES:
            coeffs = getattr(gen, name)(q, a, *P, I=i)
            self.tables[name] = [_mpoly_to_table(c, ctx) for c in coeffs]
        # ∂d3/∂η along the damping direction (damping scaled; undamped → equal damping)
        damp = params.damping
        direction = [_fmpq(d) for d in damp] if any(d != 0 for d in damp) else [fmpq(1)] * 3
        Pt = P[:6] + [P[6 + k] + t * direction[k] for k in range(3)]
        coeffs = gen.d3(q, a, *Pt, I=i)
        d_eta = []
        for c in coeffs:
            if hasattr(c, "derivative"):
                dc = c.derivative("t").subs({"t": 0})
            else:
                dc = 0
            d_eta.append(_mpoly_to_table(dc, ctx))
        self.tables["d3_deta"] = d_eta
        self._dense = {}
        self._alpha_cache = {}
        self._box_tables = {}

    def derived(self, key, make, *, family_limit: int | None = None):
        """A table derived from this model's (the stacks of the float tiers), cached on the model
        under ``key`` (a tuple or a string): ``make()`` builds it the first time.  With
        ``family_limit``, the cached keys that share ``key[0]`` (the per-α stacks) are dropped
        when that many are held."""
        got = self._dense.get(key)
        if got is None:
            got = make()
            if family_limit is not None:
                family = [k for k in self._dense if isinstance(k, tuple) and k[:1] == key[:1]]
                if len(family) >= family_limit:
                    for k in family:
                        del self._dense[k]
            self._dense[key] = got
        return got

    # dense complex-float arrays A[k, iq, ja] for the float path
    def dense(self, name, dtype=complex):
        key = (name, dtype)
        A = self._dense.get(key)
        if A is not None:
            return A
        key = (name, np.dtype(dtype).str)
        A = self._dense.get(key)
        if A is None:
            tab = self.tables[name]
            nq = 1 + max((iq for row in tab for (iq, _ja) in row), default=0)
            na = 1 + max((ja for row in tab for (_iq, ja) in row), default=0)
            A = np.zeros((len(tab), nq, na), dtype=dtype)
            for k, row in enumerate(tab):
                for (iq, ja), (re, im) in row.items():
                    A[k, iq, ja] = _to_complex_dtype(re, im, dtype)
            self._dense[key] = A
        self._dense[(name, dtype)] = A
        return A

    def dense_dd(self, name):
        """The dense table of ``name`` as double-double: (hi, lo) complex arrays, hi the exact
        coefficient rounded to float64, lo the exact remainder rounded (together within 2⁻¹⁰⁶ of
        the coefficient, relatively), cached."""
        key = (name, "dd")
        got = self._dense.get(key)
        if got is None:
            hi = self.dense(name)
            lo = np.zeros_like(hi)
            for k, row in enumerate(self.tables[name]):
                for (iq, ja), (re, im) in row.items():
                    h = hi[k, iq, ja]
                    lo[k, iq, ja] = complex(_dd_low(re, h.real), _dd_low(im, h.imag))
            got = self._dense[key] = (hi, lo)
        return got

    @functools.cached_property
    def dense_degrees(self):
        """(1 + max q-degree, 1 + max α-degree) over the dense tables."""
        shapes = [self.dense(n).shape for n in POLY_NAMES]
        return max(s[1] for s in shapes), max(s[2] for s in shapes)

    def dense_abs(self, name, dtype=complex):
        """|dense(name)| as a real array (for error bounds), cached."""
        key = (name, "abs", np.dtype(dtype).str)
        A = self._dense.get(key)
        if A is None:
            A = np.abs(self.dense(name, dtype)).astype(float if np.dtype(dtype) == np.dtype(complex)
                                                       else np.longdouble)
            self._dense[key] = A
        return A

    def box_poly(self, name, a, q):
        """``name`` as an acb_poly in p with coefficients evaluated at the balls α = ``a``,
        q = ``q`` from the exact table (each coefficient: Horner in α of acb polynomials in q)."""
        key = (name, flint.ctx.prec)
        rows = self._box_tables.get(key)
        if rows is None:
            rows = []
            for row in self.tables[name]:
                na = 1 + max((ja for (_iq, ja) in row), default=-1)
                nq = 1 + max((iq for (iq, _ja) in row), default=-1)
                cols = []
                for ja in range(na):
                    cs = [acb(0)] * nq
                    for (iq, j), (re, im) in row.items():
                        if j == ja:
                            cs[iq] = acb(arb(re), arb(im))
                    cols.append(acb_poly(cs))
                rows.append(cols)
            self._box_tables[key] = rows
        coeffs = []
        for cols in rows:
            c = acb(0)
            for P in reversed(cols):
                c = c * a + P(q)
            coeffs.append(c)
        while len(coeffs) > 1 and coeffs[-1] == 0:
            coeffs.pop()
        return acb_poly(coeffs)

    def integer_table(self, name) -> "IntegerTable":
        """The exact table of ``name`` over one common denominator (cached)."""
        key = (name, "int")
        got = self._dense.get(key)
        if got is None:
            got = self._dense[key] = IntegerTable.of(self.tables[name])
        return got

    def shifted_table(self, name) -> "IntegerTable":
        """:meth:`integer_table` in the basis x = p − q/α (cached)."""
        key = (name, "int shift")
        got = self._dense.get(key)
        if got is None:
            got = self._dense[key] = self.integer_table(name).shifted()
        return got

    def alpha_numerators(self, name, alpha: Fraction) -> "ExactArrays":
        """The q-polynomial coefficients of ``name`` at the exact α, in powers of p, as
        :class:`ExactArrays` (cached per α)."""
        key = (name, _alpha_key(alpha), "num")
        out = self._alpha_cache.get(key)
        if out is None:
            if len(self._alpha_cache) > 4096:
                self._alpha_cache.clear()
            out = self._alpha_cache[key] = self.integer_table(name).at(Fraction(alpha))
        return out

    def shifted_numerators(self, name, alpha: Fraction) -> "ExactArrays":
        """The same in powers of x = p − q/α (α ≠ 0), cached per α: near s = q − αp = 0 (the
        poles that cluster around p = q/α) this basis is far better conditioned than powers of p."""
        key = (name, _alpha_key(alpha), "shift num")
        out = self._alpha_cache.get(key)
        if out is None:
            if alpha == 0:
                raise ValueError("the shifted basis needs alpha != 0")
            out = self._alpha_cache[key] = self.shifted_table(name).at(Fraction(alpha))
        return out

    def alpha_polys(self, name, alpha: Fraction):
        """Exact q-polynomial coefficients at fixed α: list over p-power k of list over q-power
        of (re, im) fmpq pairs (trailing zero k entries kept as empty lists)."""
        key = (name, _alpha_key(alpha))
        out = self._alpha_cache.get(key)
        if out is None:
            out = self._alpha_cache[key] = self.alpha_numerators(name, alpha).fmpq_lists()
        return out

    def shifted_polys(self, name, alpha: Fraction):
        """Exact coefficients of ``name`` in the variable x = p − q/α (α ≠ 0) as polynomials in q:
        list over x-power j of list over q-power of (re, im) (see :meth:`shifted_numerators`)."""
        key = (name, _alpha_key(alpha), "shift")
        out = self._alpha_cache.get(key)
        if out is None:
            out = self._alpha_cache[key] = self.shifted_numerators(name, alpha).fmpq_lists()
        return out

    def shifted_polys_float(self, name, alpha: Fraction, dtype=complex):
        key = (name, _alpha_key(alpha), "shift", np.dtype(dtype).str)
        B = self._alpha_cache.get(key)
        if B is None:
            B = self._alpha_cache[key] = self.shifted_numerators(name, alpha).rounded(dtype)
        return B

    def alpha_polys_acb(self, name, alpha: Fraction, prec: int):
        """The q-polynomials at fixed α as acb_poly (or acb constants) at working precision ``prec``."""
        key = (name, _alpha_key(alpha), prec)
        out = self._alpha_cache.get(key)
        if out is None:
            out = []
            for cs in self.alpha_polys(name, alpha):
                if not cs:
                    out.append(None)
                elif len(cs) == 1:
                    out.append(acb(arb(cs[0][0]), arb(cs[0][1])))
                else:
                    out.append(acb_poly([acb(arb(re), arb(im)) for re, im in cs]))
            self._alpha_cache[key] = out
        return out

    def alpha_polys_float(self, name, alpha: Fraction, dtype=complex):
        """Complex-float array B[k, iq] (q-polynomial coefficients at fixed α), correctly rounded."""
        key = (name, _alpha_key(alpha), np.dtype(dtype).str)
        B = self._alpha_cache.get(key)
        if B is None:
            B = self._alpha_cache[key] = self.alpha_numerators(name, alpha).rounded(dtype)
        return B


@dataclasses.dataclass(frozen=True)
class IntegerTable:
    """An exact table per p-power k over one common denominator: the coefficient of q^iq at α is
    Σ_j (re + i·im)[k, iq, j] α^(j − shift) / denominator (numerators Python ints in object
    arrays; ``shift`` > 0 for the basis in x = p − q/α, a Laurent polynomial in α)."""

    re: np.ndarray
    im: np.ndarray
    denominator: int
    shift: int = 0

    @classmethod
    def of(cls, table) -> "IntegerTable":
        """From the per-k dicts {(iq, ja): [re, im]} of fmpq of :class:`Model`'s tables."""
        L = math.lcm(1, *(int(v.q) for row in table for pair in row.values() for v in pair))
        nq = 1 + max((iq for row in table for (iq, _ja) in row), default=0)
        na = 1 + max((ja for row in table for (_iq, ja) in row), default=0)
        re, im = (np.zeros((len(table), nq, na), dtype=object) for _ in range(2))
        for k, row in enumerate(table):
            for (iq, ja), (x, y) in row.items():
                re[k, iq, ja] = int(x.p) * (L // int(x.q))
                im[k, iq, ja] = int(y.p) * (L // int(y.q))
        return cls(re, im, L)

    def shifted(self) -> "IntegerTable":
        """The table in x = p − q/α: S_j(q) = Σ_{k ≥ j} C(k, j) (q/α)^(k−j) c_k(q), i.e.
        S[j, iq + d, ja − d + n] += C(j + d, d) T[j + d, iq, ja] (d = k − j, n the top power)."""
        K, nq, na = self.re.shape
        n = K - 1
        out = [np.zeros((K, nq + n, na + n), dtype=object) for _ in range(2)]
        for d in range(K):
            w = np.array([math.comb(j + d, d) for j in range(K - d)], dtype=object)[:, None, None]
            for o, src in zip(out, (self.re, self.im)):
                o[:K - d, d:d + nq, n - d:n - d + na] += w * src[d:]
        return IntegerTable(out[0], out[1], self.denominator, self.shift + n)

    def at(self, alpha: Fraction) -> "ExactArrays":
        """The coefficients at the exact α = N/D: one integer dot product per entry with
        N^j D^(na−1−j), over denominator · D^(na−1) · (N/D)^shift."""
        N, D = alpha.numerator, alpha.denominator
        na, s = self.re.shape[2], self.shift
        v = np.array([N ** j * D ** (na - 1 - j) for j in range(na)], dtype=object)
        re, im = self.re.dot(v), self.im.dot(v)
        k = s - (na - 1)  # the power of D that (N/D)^-s leaves in the numerators (≤ 0 in practice)
        den = self.denominator * D ** max(-k, 0) * N ** s
        if k > 0:
            re, im = re * D ** k, im * D ** k
        if den < 0:  # (a positive denominator: no −0.0 in the rounded values)
            re, im, den = -re, -im, -den
        return ExactArrays(re, im, den)


@dataclasses.dataclass(frozen=True)
class ExactArrays:
    """Exact complex coefficients c[k, iq] = (re[k, iq] + i·im[k, iq]) / denominator (numerators
    Python ints in object arrays); k a power of p (or of x = p − q/α), iq a power of q."""

    re: np.ndarray
    im: np.ndarray
    denominator: int

    def _top(self) -> np.ndarray:
        """Per row k, 1 + the highest q-power with a nonzero coefficient (0 for a zero row)."""
        nz = (self.re != 0) | (self.im != 0)
        last = nz.shape[1] - np.argmax(nz[:, ::-1], axis=1)
        return np.where(nz.any(axis=1), last, 0)

    def degree(self) -> int:
        """The highest power k with a nonzero coefficient (−1 when all vanish)."""
        nz = np.nonzero(self._top())[0]
        return int(nz[-1]) if nz.size else -1

    def fmpq_lists(self) -> list:
        """List over k of list over q-power of [re, im] fmpq pairs, trailing zeros dropped."""
        E = self.denominator
        return [[[fmpq(self.re[k, i], E), fmpq(self.im[k, i], E)] for i in range(t)]
                for k, t in enumerate(self._top().tolist())]

    def rounded(self, dtype=complex) -> np.ndarray:
        """Complex array B[k, iq] correctly rounded to ``dtype`` (float64: int / int is correctly
        rounded), q-columns up to the highest nonzero one (at least one)."""
        if np.dtype(dtype) != np.dtype(complex):
            return _polys_to_array(self.fmpq_lists(), dtype)
        nq = max(int(self._top().max(initial=0)), 1)
        B = np.zeros((self.re.shape[0], nq), dtype=complex)
        B.real = np.true_divide(self.re[:, :nq], self.denominator).astype(float)
        B.imag = np.true_divide(self.im[:, :nq], self.denominator).astype(float)
        return B


def _polys_to_array(polys, dtype):
    """Complex array B[k, iq] from per-power lists of exact (re, im) q-coefficients, correctly rounded."""
    nq = max((len(c) for c in polys), default=1) or 1
    B = np.zeros((len(polys), nq), dtype=dtype)
    for k, cs in enumerate(polys):
        for iq, (re, im) in enumerate(cs):
            B[k, iq] = _to_complex_dtype(re, im, dtype)
    return B


@memoized("equivalent_flexibility.model: exact tables of K", maxsize=64)
def _model_of(params: TrackParams) -> Model:
    return Model(params)


_LAST_MODEL = [None, None]
register("equivalent_flexibility.model: last model", lambda: _LAST_MODEL.__setitem__(slice(None), [None, None]),
         lambda: int(_LAST_MODEL[0] is not None))


def model_for(params: TrackParams) -> Model:
    """The exact tables of ``params`` (cached; the last one by identity, which spares hashing
    nine Fractions on every single-point call of a continuation)."""
    if _LAST_MODEL[0] is params:
        return _LAST_MODEL[1]
    m = _model_of(params)
    _LAST_MODEL[0], _LAST_MODEL[1] = params, m
    return m
