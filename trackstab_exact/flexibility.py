"""Equivalent flexibility K(ξ, q) by residues (Eqs. 34–43 of the paper).

.. math::

    K(ξ, q) = \\int_{-∞}^{∞} \\frac{d_2(p; q, α)}{d_3(p; q, α)} e^{i p ξ}\\, dp        (Eq. 37)

with d3 the determinant of the transformed system (Eq. 33) and d2 its minor without row and
column 1 (both generated symbolically, :mod:`trackstab_exact._generated`).  The Fourier
convention is ∂/∂ξ → ip, so for ξ ≥ 0 the contour closes in the **upper** half p-plane and

    K(ξ, q) = 2πi Σ_{Im p_k > 0} d2(p_k)/d3'(p_k) e^{i p_k ξ}       (ξ ≥ 0),
    K(ξ, q) = −2πi Σ_{Im p_k < 0} d2(p_k)/d3'(p_k) e^{i p_k ξ}      (ξ < 0),

the p_k being the (simple) zeros of d3.  deg d2 = deg d3 − 4 (also where the degree of d3
drops: α = 0 or μb α² = ηs), so at ξ = 0 both closures are valid and give the same value.

Exact input
-----------
The coefficients of d3, d2 and of their q-, α- and damping-derivatives are built once per
parameter set as exact rational polynomials in (p; q, α) from the generated code (python-flint
``fmpq_mpoly``), and at fixed α as exact polynomials in q; both paths start from these.

Precision mode (``digits=int``)
-------------------------------
Returns python-flint ``acb`` balls whose radius guarantees ``digits`` significant digits.  At a
working precision (raised until everything below holds, restored afterwards):

1. the coefficients of d3 at the exact q are acb balls; the exact degree is found exactly;
2. all roots are enclosed in pairwise disjoint balls: float seeds (numpy companion eigenvalues),
   point Newton steps for the roots that matter, and Newton inclusion discs (a root lies within
   n|d3/d3'| of any point, as den'/den = Σ 1/(z − p_k); n pairwise disjoint such discs hold one
   root each — the test of Arb's acb_poly_validate_roots).  If discs overlap (clustered or badly
   seeded roots):
   python-flint ``acb_poly.roots`` isolation and a Krawczyk-certified refinement in each box;
3. each ball's side of the real axis is decided (else more precision; a real polynomial's
   straddling ball is proved real, then the radiation rule or :class:`PoleOnRealAxisError`);
4. the residues d2/d3' e^{ipξ} on the closing side are summed in ball arithmetic; if the sum's
   relative radius is too large (near-double poles cancel, ∝ 1/separation), the precision is
   raised by the deficit — digits are never lost silently, clustered poles just cost bits.

Float mode (default)
--------------------
Vectorized numpy over arrays of q (and α); the float64 value is accepted only where an
a-posteriori bound says its relative error is below ``rtol`` (default 1e-10).  Tiers:

1. float64: coefficients by Horner in q from the exact tables (correctly rounded); roots by
   batched companion eigenvalues at every 64th point of the sorted q and Newton continuation
   from the neighbouring point in between (eigenvalues again where a continued root set fails
   its checks); Newton polish.  Per root: error bound err = (|d3(p)| + 2nε Σ c̄_j|p|^j)/|d3'(p)|,
   side decided only if |Im p| ≥ 4 err, separation ≥ 50 err; per point: the residue terms'
   linearized errors and the cancellation Σ|terms|/|Σ|.  For rows that fail, the same in the
   variable x = p − q/α (the poles that cluster around s = q − αp = 0 are ill-conditioned in
   powers of p and well-conditioned in x), the better basis chosen per root;
2. numpy longdouble (64-bit mantissa on x86) for the rows still failing, seeded by their
   float64 roots;
3. precision mode at ``fallback_digits`` = digits(rtol) + 3.

So a float result is never silently wrong; ``return_info=True`` tells which tier produced each
point and the estimates (:class:`FlexibilityInfo`), ``FLEXIBILITY_STATS`` counts them.  Float
mode reads float α, q as their exact binary values (the fallback evaluates at those); with
damping η, K varies on a q-scale ~η, so the float input itself limits the meaningful digits to
about ε|q|/η (the result is still K at the binary q to ``rtol``).

Identities (tested in ``tests/test_flexibility.py``)
----------------------------------------------------
* K(0, −q) = conj K(0, q) for real q (d3(−p̄; −q) = conj d3(p; q)).
* q = 0 is the steady state: 4 ηC K(0, 0)/π is the deflection under the moving force; for α → 0,
  no damping, ηs = 0 it equals κ_eff^(−3/4), 1/κ_eff = 1/κp + 1/κb + 1.
* K(0, q) → 0 for |q| → ∞ (like |q|^(−3/2) for the beam term).

Radiation limit
---------------
With ``radiation=True`` a pole on the real axis (undamped model, or damping too small to decide
the side within the enclosure) is assigned to the half plane it moves to under a small positive
increase of the damping: the sign of Im dp/dη, dp/dη = −(∂d3/∂η)/(∂d3/∂p), with all three damping
ratios scaled by η (for an undamped model: ηp = ηb = ηf = η).  ∂d3/∂η is an exact polynomial
(derivative of the generated d3 along the damping direction).
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import math
import numbers
from fractions import Fraction

import flint
import numpy as np
from flint import acb, acb_poly, arb, fmpq

from trackstab_exact import polynomials as gen
from trackstab_exact._numbers import GaussianRational, shown, to_complex_fraction, to_fraction
from trackstab_exact._numbers import fraction_to_fmpq as _fmpq
from trackstab_exact.guards import require_static_stability
from trackstab_exact.params import TrackParams, _short
from trackstab_exact.progress import resolve as _resolve_progress
from trackstab_exact.results import ArrayResult, TableMixin, certified

__all__ = [
    "flexibility",
    "residue_integral",
    "FlexibilityInfo",
    "PoleOnRealAxisError",
    "FLEXIBILITY_STATS",
    "working_precision",
    "flexibility_point",
    "FlexibilityPoint",
    "flexibility_box",
]

_LOG2_10 = math.log2(10)
_EPS = np.finfo(float).eps
_EPS_LD = float(np.finfo(np.longdouble).eps)
#: numpy longdouble is wider than float64 here (x86 80-bit): used as the second float tier
_HAVE_LD = _EPS_LD < 1e-17
#: default cap of the working precision in precision mode (bits)
DEFAULT_MAXPREC = 8192


class PoleOnRealAxisError(ValueError):
    """A pole of d2/d3 lies on the real p-axis within its enclosure (K undefined without a rule).

    Pass ``radiation=True`` for the limit of vanishing positive damping.
    """


class _NeedPrecision(Exception):
    """Internal: retry at a higher working precision (optionally with a bit-count hint)."""

    def __init__(self, bits=None):
        super().__init__(bits)
        self.bits = bits


@contextlib.contextmanager
def working_precision(bits: int):
    """Context manager setting ``flint.ctx.prec`` to ``bits`` and restoring it afterwards."""
    old = flint.ctx.prec
    flint.ctx.prec = int(bits)
    try:
        yield
    finally:
        flint.ctx.prec = old


# ----------------------------------------------------------------------------- statistics
@dataclasses.dataclass
class _Stats:
    """Counters of the float path (module-level; reset with ``FLEXIBILITY_STATS.reset()``)."""

    float_points: int = 0
    fallback_points: int = 0
    continued_points: int = 0
    longdouble_points: int = 0
    shifted_points: int = 0
    eig_points: int = 0
    precision_calls: int = 0

    def reset(self):
        for f in dataclasses.fields(self):
            setattr(self, f.name, 0)

    def as_dict(self):
        return dataclasses.asdict(self)


FLEXIBILITY_STATS = _Stats()


@dataclasses.dataclass(frozen=True)
class FlexibilityInfo:
    """How float-mode values were obtained (``return_info=True``).

    Attributes
    ----------
    rel_error : ndarray of float
        A-posteriori relative error estimate of the returned value per point (for tier 3 the
        guaranteed 10^-fallback_digits).
    rel_error_float64 : ndarray of float
        The float64 (tier 1) estimate, before any fallback.
    fallback : ndarray of bool
        True where the point was recomputed in precision mode (``fallback_digits`` digits).
    tier : ndarray of int8
        1 float64, 2 longdouble (float64 estimate above rtol), 3 precision mode.
    min_im_margin : ndarray of float
        min_k |Im p_k| / (root error estimate) — how clearly the poles' sides were decided
        (float64 tier; sides are accepted from 4 on).
    min_separation : ndarray of float
        min_k (distance to the nearest other pole) / (root error estimate) (accepted from 50 on).
    cancellation : ndarray of float
        Σ|residue terms| / |Σ residue terms|.
    fallback_digits : int
    """

    rel_error: np.ndarray
    rel_error_float64: np.ndarray
    fallback: np.ndarray
    min_im_margin: np.ndarray
    min_separation: np.ndarray
    cancellation: np.ndarray
    fallback_digits: int
    tier: np.ndarray = None

    @property
    def n_fallback(self) -> int:
        return int(np.count_nonzero(self.fallback))


class FlexibilityValues(ArrayResult, TableMixin):
    """Float-mode K(ξ, q) on arrays (result of :func:`flexibility`): a complex numpy array that
    also prints (q, α, Re K, Im K; long arrays by head and tail), converts (``to_frame()``,
    ``to_csv()``) and plots (:meth:`plot`).  ``values`` is the bare array; arithmetic and numpy
    functions give plain arrays, as before.
    """

    def _columns(self):
        m = self._meta
        K = self.values.ravel()
        q = np.broadcast_to(np.asarray(m["q"]), self.shape).ravel()
        a = np.broadcast_to(np.asarray(m["alpha"], dtype=float), self.shape).ravel()
        return a, q, K

    def _n_records(self) -> int:
        return int(self.size)

    def _records_at(self, idx) -> list[dict]:
        a, q, K = self._columns()
        real_q = not np.iscomplexobj(q) or np.all(np.imag(q) == 0)
        return [{"alpha": float(a[i]), "q": float(np.real(q[i])) if real_q else complex(q[i]),
                 "Re K": float(K[i].real), "Im K": float(K[i].imag)} for i in idx]

    def to_records(self) -> list[dict]:
        return self._records_at(range(self.size))

    @property
    def table_title(self) -> str:  # type: ignore[override]
        return f"K(ξ={_short(Fraction(self._meta['xi']))}, q) (Eq. 37) for {self._meta['params']}"

    def plot(self, ax=None, title=None):
        """Re K and Im K against q (or against α when q is fixed)."""
        from trackstab_exact.plotting import plot_flexibility

        a, q, K = self._columns()
        x = np.real(q) if np.ptp(np.real(q)) > 0 or np.ptp(a) == 0 else a
        fig = plot_flexibility(x, K, title=title or self.table_title, ax=ax)
        if x is a:
            fig.axes[-1].set_xlabel("α")
        return fig


# ----------------------------------------------------------------------------- exact tables
_POLY_NAMES = ("d3", "d2", "d3_dq", "d2_dq", "d3_dalpha", "d2_dalpha")


def _to_real_dtype(x, dtype):
    """An fmpq correctly rounded (to ~1 ulp) to a numpy float type (float64 or longdouble)."""
    if x == 0:
        return dtype(0)
    if dtype is np.float64 or dtype is float:
        return int(x.p) / int(x.q)  # int / int is correctly rounded
    with working_precision(192):
        return dtype(arb(x).str(26, radius=False))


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


class _Model:
    """Exact coefficient tables of d3, d2 and derivatives as polynomials in (p; q, α)."""

    def __init__(self, params: TrackParams):
        self.params = params
        ctx = flint.fmpq_mpoly_ctx.get(("q", "a", "i", "t"), "lex")
        q, a, i, t = ctx.gens()
        P = list(params.as_tuple(_fmpq))
        self.tables = {}
        for name in _POLY_NAMES:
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

    @functools.cached_property
    def dense_degrees(self):
        """(1 + max q-degree, 1 + max α-degree) over the dense tables."""
        shapes = [self.dense(n).shape for n in _POLY_NAMES]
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

    def alpha_polys(self, name, alpha: Fraction):
        """Exact q-polynomial coefficients at fixed α: list over p-power k of list over q-power
        of (re, im) fmpq pairs (trailing zero k entries kept as empty lists)."""
        key = (name, alpha)
        out = self._alpha_cache.get(key)
        if out is None:
            al = _fmpq(alpha)
            out = []
            for row in self.tables[name]:
                nq = 1 + max((iq for (iq, _ja) in row), default=-1)
                cs = [[fmpq(0), fmpq(0)] for _ in range(nq)]
                for (iq, ja), (re, im) in row.items():
                    w = al ** ja
                    cs[iq][0] += re * w
                    cs[iq][1] += im * w
                while cs and cs[-1][0] == 0 and cs[-1][1] == 0:
                    cs.pop()
                out.append(cs)
            if len(self._alpha_cache) > 4096:
                self._alpha_cache.clear()
            self._alpha_cache[key] = out
        return out

    def shifted_polys(self, name, alpha: Fraction):
        """Exact coefficients of ``name`` in the variable x = p − q/α (α ≠ 0) as polynomials in q:
        list over x-power j of list over q-power of (re, im).  Near s = q − αp = 0 (the poles
        that cluster around p = q/α) this basis is far better conditioned than powers of p."""
        key = (name, alpha, "shift")
        out = self._alpha_cache.get(key)
        if out is None:
            if alpha == 0:
                raise ValueError("the shifted basis needs alpha != 0")
            ainv = 1 / _fmpq(alpha)
            polys = self.alpha_polys(name, alpha)
            n = len(polys) - 1
            acc = [dict() for _ in range(n + 1)]
            for k, cs in enumerate(polys):
                for i, (re, im) in enumerate(cs):
                    if re == 0 and im == 0:
                        continue
                    for j in range(k + 1):
                        w = math.comb(k, j) * ainv ** (k - j)
                        cell = acc[j].setdefault(i + k - j, [fmpq(0), fmpq(0)])
                        cell[0] += re * w
                        cell[1] += im * w
            out = []
            for d in acc:
                nq = 1 + max(d, default=-1)
                cs = [d.get(t, [fmpq(0), fmpq(0)]) for t in range(nq)]
                while cs and cs[-1][0] == 0 and cs[-1][1] == 0:
                    cs.pop()
                out.append(cs)
            self._alpha_cache[key] = out
        return out

    def shifted_polys_float(self, name, alpha: Fraction, dtype=complex):
        key = (name, alpha, "shift", np.dtype(dtype).str)
        B = self._alpha_cache.get(key)
        if B is None:
            B = _polys_to_array(self.shifted_polys(name, alpha), dtype)
            self._alpha_cache[key] = B
        return B

    def alpha_polys_acb(self, name, alpha: Fraction, prec: int):
        """The q-polynomials at fixed α as acb_poly (or acb constants) at working precision ``prec``."""
        key = (name, alpha, prec)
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
        key = (name, alpha, np.dtype(dtype).str)
        B = self._alpha_cache.get(key)
        if B is None:
            B = _polys_to_array(self.alpha_polys(name, alpha), dtype)
            self._alpha_cache[key] = B
        return B


def _polys_to_array(polys, dtype):
    """Complex array B[k, iq] from per-power lists of exact (re, im) q-coefficients, correctly rounded."""
    nq = max((len(c) for c in polys), default=1) or 1
    B = np.zeros((len(polys), nq), dtype=dtype)
    for k, cs in enumerate(polys):
        for iq, (re, im) in enumerate(cs):
            B[k, iq] = _to_complex_dtype(re, im, dtype)
    return B


@functools.lru_cache(maxsize=64)
def _model_of(params: TrackParams) -> _Model:
    return _Model(params)


_LAST_MODEL = [None, None]


def _model(params: TrackParams) -> _Model:
    """The exact tables of ``params`` (cached; the last one by identity, which spares hashing
    nine Fractions on every single-point call of a continuation)."""
    if _LAST_MODEL[0] is params:
        return _LAST_MODEL[1]
    m = _model_of(params)
    _LAST_MODEL[0], _LAST_MODEL[1] = params, m
    return m


# ----------------------------------------------------------------------------- exact helpers
def _exact_eval(cs, q: GaussianRational) -> GaussianRational:
    """Exact value of Σ (re + i im) q^j for a list of (re, im) fmpq pairs."""
    acc = GaussianRational(0)
    for re, im in reversed(cs):
        acc = acc * q + GaussianRational(Fraction(int(re.p), int(re.q)), Fraction(int(im.p), int(im.q)))
    return acc


def _acb_from_gauss(g: GaussianRational):
    return acb(arb(_fmpq(g.re)), arb(_fmpq(g.im)))


def _target_bits(digits: int) -> int:
    return int(math.ceil(digits * _LOG2_10)) + 2


def _acb_ok(x, bits) -> bool:
    return x.is_finite() and x.rel_accuracy_bits() >= bits


def _rad(x):
    """An upper bound (arb) of the half-width of an acb box (max of real and imaginary radius)."""
    r1, r2 = x.real.rad(), x.imag.rad()
    return r1 if r1 >= r2 else r2


def _krawczyk(den: acb_poly, dden: acb_poly, m, rho_start, rho_max=None, tries: int = 10):
    """Certify a root near the exact point ``m``: the smallest box B = m ± ρ (ρ from ``rho_start``
    growing ×16) with K(B) = m − Y den(m) + (1 − Y den'(B))(B − m) ⊂ B, Y ≈ 1/den'(m).

    K(B) ⊂ B proves that z ↦ z − Y den(z) maps B into itself (for z ∈ B, den(z) − den(m) ∈
    (z − m)·hull den'(B) and the box enclosure of den'(B) is convex), hence a root in B (Brouwer);
    (Uniqueness is not needed: deg pairwise disjoint such balls hold all the roots, one each.)
    Returns the ball K(B) or None.
    """
    d = dden(m)
    if d.contains(0):
        return None
    Y = acb((1 / d).mid())
    f = den(m)
    rho = rho_start
    for _ in range(tries):
        if rho_max is not None and rho > rho_max:
            return None
        B = m + acb(arb(0, rho), arb(0, rho))
        Kb = m - Y * f + (1 - Y * dden(B)) * (B - m)
        if B.contains(Kb):
            return Kb
        rho = rho * 16
    return None


def _newton_point(den: acb_poly, dden: acb_poly, z, floor_rel, max_iter: int = 12):
    """Point Newton iterations from ``z`` (acb, exact); returns (m, error guess as arb) or None.

    Stops when the step is below ``floor_rel``·|m|, when the quadratic-convergence prediction of
    the next step (s_k³/s_{k−1}²) is, or when the steps stop halving (rounding level).  The
    returned error guess only seeds the Krawczyk radius; nothing relies on it being rigorous.
    """
    m = z
    prev = None
    step = None
    for _ in range(max_iter):
        d = dden(m)
        if d.contains(0):
            return None
        dm = den(m) / d
        step = abs(dm).upper()
        m = acb((m - dm).mid())
        lim = floor_rel * abs(m).upper()
        if step <= lim:
            return m, step
        if prev is not None:
            if not step < 0.5 * prev:
                return m, step
            if prev > 0:
                pred = step * step * step / (prev * prev)
                if pred <= lim:
                    return m, max(pred, lim)
        prev = step
    return m, step


def _disjoint(balls) -> bool:
    n = len(balls)
    for i in range(n):
        for j in range(i + 1, n):
            if balls[i].overlaps(balls[j]):
                return False
    return True


def _float_seeds(den: acb_poly):
    """Double-precision approximations of the roots of ``den`` (from the midpoints) or None."""
    c = [complex(x.mid()) for x in den.coeffs()]
    n = len(c) - 1
    if n < 1 or c[-1] == 0 or not all(math.isfinite(v.real) and math.isfinite(v.imag) for v in c):
        return None
    C = np.array(c, dtype=complex)[None, :]
    with np.errstate(all="ignore"):
        R = _companion_roots(C)[0]
    if not np.all(np.isfinite(R)):
        return None
    return R


def _refine_within(den: acb_poly, dden: acb_poly, box, prec: int):
    """A small certified ball of the single root in ``box`` (Newton from its midpoint, Krawczyk
    with growing radius, accepted only inside ``box``); ``box`` itself if that fails."""
    floor_rel = arb(2) ** (-prec + 8)
    res = _newton_point(den, dden, acb(box.mid()), floor_rel, max_iter=60)
    if res is None:
        return box
    m, step = res
    if not box.contains(m):
        return box
    rho = max(8 * step, floor_rel * abs(m).upper())
    if rho == 0:
        rho = arb(2) ** (-prec)
    r0 = _rad(box)
    for _ in range(12):
        if not rho < r0:
            break
        ball = _krawczyk(den, dden, m, rho, tries=1)
        if ball is not None and box.contains(ball):
            return ball
        rho = rho * 16
    return box


def _flint_isolate(den: acb_poly, prec: int):
    """python-flint isolation (acb_poly.roots; internal precision up to 16·prec)."""
    try:
        return den.roots(maxprec=16 * prec)
    except ValueError:
        raise _NeedPrecision() from None


def _real_root_proved(balls, i) -> bool:
    """For a real polynomial: the hull H of ball i and its mirror image meets no other ball ⇒ H
    holds exactly one root r, and conj(r) ∈ H ⇒ r is real."""
    b = balls[i]
    H = acb(b.real, arb(0, abs(b.imag).upper()))
    return all(not H.overlaps(o) for j, o in enumerate(balls) if j != i)


def _newton_disc_balls(den: acb_poly, dden: acb_poly, mids):
    """Inclusion discs for all roots from approximations ``mids`` (exact acb points).

    Since den'/den(z) = Σ_k 1/(z − p_k), some root lies within n |den(z)/den'(z)| of any z (n the
    degree) — the bound Arb's acb_poly_validate_roots uses.  If the n discs around the n points
    are pairwise disjoint, each holds exactly one root (n disjoint discs, each with a root, and n
    roots).  Returns boxes around the discs, or None if two overlap or den' may vanish.
    """
    n = len(mids)
    if n != den.degree():
        return None
    out = []
    for z in mids:
        d = dden(z)
        if d.contains(0):
            return None
        r = n * abs(den(z) / d).upper()
        out.append(z + acb(arb(0, r), arb(0, r)))
    if not _disjoint(out):
        return None
    return out


def _newton_mid(den: acb_poly, dden: acb_poly, z, prec: int):
    """Point Newton refinement of an exact approximation ``z`` to about the working precision
    (returns the new exact midpoint; never used as a proof)."""
    res = _newton_point(den, dden, z, arb(2) ** (-prec + 8))
    return z if res is None else res[0]


def _roots_and_sides(den: acb_poly, prec: int, maxprec: int, seeds, *, want: int, real_poly: bool,
                     radiation: bool, direction_poly=None):
    """Certified root balls of ``den`` and their sides (+1 upper, −1 lower half plane).

    Float seeds (given, or numpy companion eigenvalues) are refined by point Newton steps where it
    matters — roots on the side ``want`` (whose residues are summed) and roots whose side the
    first enclosure leaves open — and all roots are enclosed together by Newton inclusion discs
    (:func:`_newton_disc_balls`); if those overlap, python-flint isolation plus Krawczyk
    refinement is used instead.  A ball straddling the real axis: for a real polynomial
    it is proved real (:func:`_real_root_proved`); then, or at ``maxprec``, the radiation rule
    decides (sign of Im dp/dη = −∂_η den/∂_p den) or :class:`PoleOnRealAxisError` is raised;
    otherwise the precision is raised.
    """
    dden = den.derivative()
    n = den.degree()
    if seeds is None:
        seeds = _float_seeds(den)
    balls = None
    if seeds is not None and len(seeds) == n and all(
            math.isfinite(complex(z).real) and math.isfinite(complex(z).imag) for z in seeds):
        zs = [complex(z) for z in seeds]
        mids = [acb(z) for z in zs]
        refined = [False] * n
        for i, z in enumerate(zs):
            if (z.imag > 0) == (want > 0) and z.imag != 0:
                mids[i] = _newton_mid(den, dden, mids[i], prec)
                refined[i] = True
        balls = _newton_disc_balls(den, dden, mids)
        for _ in range(3):
            if balls is None:
                break
            todo = [i for i, b in enumerate(balls) if not refined[i] and (
                not (b.imag > 0 or b.imag < 0) or (b.imag > 0) == (want > 0))]
            if not todo:
                break
            for i in todo:
                mids[i] = _newton_mid(den, dden, mids[i], prec)
                refined[i] = True
            balls = _newton_disc_balls(den, dden, mids)
    if balls is None:
        balls = [_refine_within(den, dden, b, prec) for b in _flint_isolate(den, prec)]
    sides = []
    for i in range(len(balls)):
        b = balls[i]
        im = b.imag
        if im > 0:
            sides.append(1)
            continue
        if im < 0:
            sides.append(-1)
            continue
        is_real = real_poly and _real_root_proved(balls, i)
        if not is_real and prec < maxprec:
            raise _NeedPrecision()
        where = complex(b.mid())
        if not radiation:
            if is_real:
                raise PoleOnRealAxisError(
                    f"a pole of the integrand lies on the real p-axis (p = {where.real:.15g}); the model "
                    "is undamped at real q. Pass radiation=True for the limit of vanishing positive "
                    "damping, or give damping.")
            raise PoleOnRealAxisError(
                f"cannot decide the side of the pole p ≈ {where:.15g} relative to the real axis at "
                f"{prec} bits (|Im p| below the enclosure); pass radiation=True for the limit of "
                "vanishing positive damping, or raise maxprec.")
        v = -direction_poly(b) / dden(b)
        if v.imag > 0:
            sides.append(1)
        elif v.imag < 0:
            sides.append(-1)
        elif prec < maxprec:
            raise _NeedPrecision()
        else:
            raise PoleOnRealAxisError(
                f"the pole p ≈ {where:.15g} lies on the real axis and its first-order damping shift "
                "Im dp/dη is not decided: the radiation limit is undetermined at first order")
    return balls, sides, dden


def _residue_terms(num: acb_poly, den: acb_poly, roots, sides, xi_ball, close_up: bool):
    """Residues d2/d3' e^{ipξ} at the roots on the closing side, and their sum."""
    dden = den.derivative()
    S = acb(0)
    want = 1 if close_up else -1
    for p, s in zip(roots, sides):
        if s != want:
            continue
        t = num(p) / dden(p)
        if xi_ball is not None:
            t = t * (acb(0, 1) * p * xi_ball).exp()
        S += t
    return S


def _precision_loop(attempt, digits, maxprec, prec0=None):
    """Run ``attempt(prec)`` with increasing precision until it returns a result."""
    bits = _target_bits(digits)
    prec = prec0 or (bits + 32)
    last = None
    while True:
        with working_precision(prec):
            try:
                return attempt(prec, bits)
            except _NeedPrecision as e:
                last = e
        if prec >= maxprec:
            raise ValueError(
                f"could not reach {digits} digits within maxprec={maxprec} bits "
                "(result zero to within its enclosure, or the input is ill-posed at this precision)")
        nxt = 2 * prec
        if last is not None and last.bits:
            nxt = max(nxt, last.bits)
        prec = min(nxt, maxprec)


# ----------------------------------------------------------------------------- argument parsing
def _check_params(params):
    if not isinstance(params, TrackParams):
        raise ValueError(f"params must be a TrackParams, got {type(params).__name__}")
    return require_static_stability(params)


def _check_digits(digits):
    if isinstance(digits, bool) or not isinstance(digits, numbers.Integral) or digits < 1:
        raise ValueError(f"digits must be a positive integer or None, got {digits!r}")
    return int(digits)


def _exact_real(x, name, *, nonnegative=False, binary_float=False):
    if binary_float and isinstance(x, (float, np.floating)):
        if not math.isfinite(x):
            raise ValueError(f"{name} must be finite, got {shown(x)}")
        f = Fraction(float(x))
    else:
        f = to_fraction(x, name)
    if nonnegative and f < 0:
        raise ValueError(f"{name} must be >= 0, got {shown(x)}")
    return f


def _gauss_binary(x) -> GaussianRational:
    """A float/complex number read exactly as its binary value."""
    c = complex(x)
    return GaussianRational(Fraction(c.real), Fraction(c.imag))


def _exact_complex(x, name, *, binary_float=False):
    if binary_float and isinstance(x, (float, complex, np.floating, np.complexfloating)):
        c = complex(x)
        if not (math.isfinite(c.real) and math.isfinite(c.imag)):
            raise ValueError(f"{name} must be finite, got {shown(x)}")
        return GaussianRational(Fraction(c.real), Fraction(c.imag))
    if isinstance(x, (flint.acb,)) and not x.is_finite():
        raise ValueError(f"{name} must be finite, got {x}")
    g = to_complex_fraction(x, name)
    return g


# ----------------------------------------------------------------------------- precision mode
def _exact_degree(polys, q: GaussianRational) -> int:
    """Exact p-degree of a coefficient list of q-polynomials at the exact point q."""
    k = len(polys) - 1
    while k >= 0:
        cs = polys[k]
        if cs and (len(cs) == 1 or _exact_eval(cs, q) != GaussianRational(0)):
            return k
        k -= 1
    return -1


def _eval_qpolys(qpolys, qa, n=None):
    """acb_poly in p whose coefficients are the q-polynomials evaluated at the ball ``qa``."""
    if n is not None:
        qpolys = qpolys[: n + 1]
    zero = acb(0)
    return acb_poly([zero if c is None else (c if isinstance(c, acb) else c(qa)) for c in qpolys])


def _flexibility_precision(model: _Model, alpha: Fraction, q: GaussianRational, xi: Fraction,
                           digits: int, derivative, radiation: bool, maxprec: int, seeds=None):
    """K (and derivatives) at one exact (α, q) as acb balls with ``digits`` correct digits."""
    FLEXIBILITY_STATS.precision_calls += 1
    want_q = derivative in (True, "both")
    want_a = derivative == "both"
    params = model.params
    real_poly = params.undamped and q.im == 0
    deg = _exact_degree(model.alpha_polys("d3", alpha), q)
    if deg < 1:
        raise ValueError(f"d3 has degree {deg} in p at alpha={alpha}, q={q}: K is not defined")
    d2p = model.alpha_polys("d2", alpha)
    if len(d2p) - 1 > deg - 2:
        ndeg = _exact_degree(d2p, q)
        if ndeg > deg - 2 and not (xi != 0 and ndeg <= deg - 1):
            raise ValueError(f"deg d2 = {ndeg} > deg d3 - 2 = {deg - 2}: the integral does not converge")
    seed_box = [seeds]
    names = [n for n, flag in (("dq", want_q), ("dalpha", want_a)) if flag]

    def attempt(prec, bits):
        qa = _acb_from_gauss(q)

        def pcoeffs(name, n=None):
            return _eval_qpolys(model.alpha_polys_acb(name, alpha, prec), qa, n)

        polys = _BallPolys(pcoeffs("d3", deg), pcoeffs("d2"),
                           [(pcoeffs("d3_" + n, deg), pcoeffs("d2_" + n)) for n in names],
                           pcoeffs("d3_deta", deg) if radiation else None)
        out, seed_box[0] = _ball_residues(polys, xi, prec, maxprec, seed_box[0], bits,
                                          real_poly=real_poly, radiation=radiation)
        return out[0] if len(out) == 1 else tuple(out)

    return _precision_loop(attempt, digits, maxprec)


@dataclasses.dataclass
class _BallPolys:
    """The acb polynomials in p of one evaluation: den = d3, num = d2, (∂d3, ∂d2) pairs of the
    parameter derivatives wanted, and the damping direction of d3 (radiation rule) or None."""

    den: acb_poly
    num: acb_poly
    extras: list
    deta: object = None


def _ball_residues(polys: _BallPolys, xi, prec, maxprec, seeds, bits, *, real_poly=False,
                   radiation=False):
    """[K, ∂K…] by residues in ball arithmetic from the polynomials of one evaluation (exact
    coefficients, or balls covering a box of (α, q)); ``bits`` = None accepts any finite
    enclosure (box mode), else :class:`_NeedPrecision` until the relative accuracy is ``bits``.
    Returns (values, root midpoints for seeding)."""
    den, num = polys.den, polys.num
    close_up = xi >= 0
    xa = arb(_fmpq(xi)) if xi != 0 else None
    if den.coeffs()[-1].contains(0):
        raise _NeedPrecision()
    want = 1 if close_up else -1
    roots, sides, dden = _roots_and_sides(den, prec, maxprec, seeds, want=want, real_poly=real_poly,
                                          radiation=radiation, direction_poly=polys.deta)
    two_pi_i = acb(0, 2) * arb.pi()
    sgn = two_pi_i if close_up else -two_pi_i

    def accurate(x):
        if bits is None:
            if not x.is_finite():
                raise _NeedPrecision()
        elif not _acb_ok(x, bits):
            raise _NeedPrecision(prec + max(32, bits - max(x.rel_accuracy_bits(), 0)))
        return x

    K = acb(0)
    terms = []
    for p, s_ in zip(roots, sides):
        if s_ != want:
            continue
        e = (acb(0, 1) * p * xa).exp() if xa is not None else None
        D1 = dden(p)
        N0 = num(p)
        r = N0 / D1
        terms.append((p, e, D1, N0, r))
        K += r if e is None else r * e
    out = [accurate(sgn * K)]
    if polys.extras:
        ddden = dden.derivative()
        dnum = num.derivative()
    for Dv, Nv in polys.extras:
        dDv = Dv.derivative()
        G = acb(0)
        for p, e, D1, N0, r in terms:
            dp = -Dv(p) / D1
            g = (Nv(p) + dnum(p) * dp) / D1 - N0 * (dDv(p) + ddden(p) * dp) / (D1 * D1)
            if e is not None:
                g = (g + r * acb(0, 1) * xa * dp) * e
            G += g
        out.append(accurate(sgn * G))
    return out, [complex(r.mid()) for r in roots]


def flexibility_box(params, alpha, q, *, prec=128):
    """Enclosures of K(0, q), ∂K/∂q, ∂K/∂α valid for EVERY (α, q) in a box (ball arithmetic).

    ``alpha`` is an ``arb`` ball (real) and ``q`` an ``acb`` ball (or exact numbers); the
    coefficients of d3, d2 and their derivatives are evaluated on the box from the dense exact
    tables, so each coefficient ball covers its values over the box, and the pole enclosures
    (Newton inclusion discs / Krawczyk) hold for every polynomial of the family.  This is the
    Jacobian over a box that interval Newton (Krawczyk) tests need.  Returns (K, Kq, Ka) as acb
    balls, or None if the box is too large for the poles to be separated or their sides decided.

    Examples
    --------
    >>> import flint, trackstab_exact as ts
    >>> P = ts.TrackParams.preset("case4").with_damping("1e-6")
    >>> K, Kq, Ka = ts.flexibility_box(P, flint.arb("0.4517", 1e-12), flint.acb("0.05", 0))
    >>> K.contains(ts.flexibility(P, "0.4517", "0.05", digits=20))
    True
    """
    _check_params(params)
    model = _model(params)
    with working_precision(int(prec)):
        a = alpha if isinstance(alpha, arb) else arb(_fmpq(_exact_real(alpha, "alpha", nonnegative=True)))
        if isinstance(q, acb):
            qa = q
        elif isinstance(q, arb):
            qa = acb(q)
        else:
            qa = _acb_from_gauss(_exact_complex(q, "q"))
        if not a > 0:
            raise ValueError("alpha must be a ball of positive numbers")
        polys = _BallPolys(model.box_poly("d3", a, qa), model.box_poly("d2", a, qa),
                           [(model.box_poly("d3_" + n, a, qa), model.box_poly("d2_" + n, a, qa))
                            for n in ("dq", "dalpha")])
        deg = polys.den.degree()
        polys.extras = [(Dv if Dv.degree() <= deg else acb_poly(Dv.coeffs()[:deg + 1]), Nv)
                        for Dv, Nv in polys.extras]
        try:
            out, _ = _ball_residues(polys, 0, int(prec), int(prec), None, None)
        except (_NeedPrecision, PoleOnRealAxisError):
            return None
    return tuple(out)


# ----------------------------------------------------------------------------- float core
#: batches of at most this many rows are evaluated through power tables (a few numpy calls)
#: instead of Horner loops (one numpy call per coefficient): the single-point path
_SMALL = 4


def _powers(x, n):
    """x^0 … x^n along a new last axis (cumulative products; same dtype as x)."""
    V = np.empty(x.shape + (n + 1,), dtype=x.dtype)
    V[..., 0] = 1
    if n:
        V[..., 1:] = x[..., None]
        np.cumprod(V[..., 1:], axis=-1, out=V[..., 1:])
    return V


def _small_powers(x, n):
    """The power table of x for a small batch (see :data:`_SMALL`), else None."""
    return _powers(x, n) if x.shape[0] <= _SMALL else None


def _horner_cols(C, x, V=None):
    """Σ_k C[:, k] x^k (C shape (N, n+1); x shape (N,) or (N, m), evaluated row-wise).

    ``V``: a power table of x (:func:`_powers`, at least n + 1 powers) to evaluate with instead."""
    n = C.shape[-1] - 1
    if V is None and C.shape[0] <= _SMALL:
        V = _powers(np.asarray(x, dtype=np.result_type(C, x)), n)
    if V is not None:
        dt = np.result_type(C, V)
        return np.einsum("n...k,nk->n...", V[..., :n + 1].astype(dt, copy=False), C.astype(dt, copy=False))
    if x.ndim == 2:
        acc = np.empty(x.shape, dtype=np.result_type(C, x))
        acc[...] = C[:, n:n + 1]
        for k in range(n - 1, -1, -1):
            acc *= x
            acc += C[:, k:k + 1]
        return acc
    acc = C[:, n].astype(np.result_type(C, x))
    for k in range(n - 1, -1, -1):
        acc = acc * x + C[:, k]
    return acc


def _horner_d(C, x, nder=1, V=None):
    """Row-wise value and the first ``nder`` (1 or 2) derivatives at x (N, m) in one pass
    (``V``: a power table of x to evaluate with, as in :func:`_horner_cols`)."""
    n = C.shape[-1] - 1
    dt = np.result_type(C, x)
    if V is None and C.shape[0] <= _SMALL:
        V = _powers(x.astype(dt), n)
    if V is not None:
        V = V[..., :n + 1]
        k = np.arange(n + 1)
        Cd = C.astype(dt, copy=False)
        f = np.einsum("nmk,nk->nm", V, Cd)
        d1 = np.einsum("nmk,nk->nm", V[..., :-1], Cd[:, 1:] * k[1:])
        if nder > 1:
            return f, d1, np.einsum("nmk,nk->nm", V[..., :-2], Cd[:, 2:] * (k[2:] * k[1:-1]))
        return f, d1
    f = np.empty(x.shape, dtype=dt)
    f[...] = C[:, n:n + 1]
    d1 = np.zeros(x.shape, dtype=dt)
    d2 = np.zeros(x.shape, dtype=dt) if nder > 1 else None
    for k in range(n - 1, -1, -1):
        if d2 is not None:
            d2 *= x
            d2 += d1
        d1 *= x
        d1 += f
        f *= x
        f += C[:, k:k + 1]
    if d2 is not None:
        return f, d1, 2 * d2
    return f, d1


def _companion_roots(C):
    """All roots of the rows of C (ascending coefficients, C[:, -1] != 0) via batched eigvals."""
    N, m = C.shape
    n = m - 1
    if n == 1:
        return (-C[:, 0] / C[:, 1])[:, None]
    with np.errstate(all="ignore"):
        a = C[:, :n] / C[:, n:]
    M = np.zeros((N, n, n), dtype=complex)
    M[:, 0, :] = -a[:, ::-1]
    idx = np.arange(n - 1)
    M[:, idx + 1, idx] = 1.0
    ok = np.isfinite(M).all(axis=(1, 2))
    R = np.full((N, n), np.nan + 0j)
    if ok.any():
        R[ok] = np.linalg.eigvals(M[ok])
    FLEXIBILITY_STATS.eig_points += int(N)
    return R


def _newton_steps(C, R, iters):
    """Simultaneous (independent) Newton steps on the roots R (N, n); returns (R, |last step|)."""
    step = np.zeros(R.shape)
    for _ in range(iters):
        f, d = _horner_d(C, R)
        with np.errstate(all="ignore"):
            dz = f / d
        dz = np.where(np.isfinite(dz), dz, 0)
        R = R - dz
        step = np.abs(dz)
    return R, step


def _continued_roots(C, order, block):
    """Roots of the rows of C continued along ``order``: companion eigenvalues at every
    ``block``-th point, then waves of Newton steps seeded by the previous point's roots."""
    N, n1 = C.shape
    Cs = C[order]
    R = np.empty((N, n1 - 1), dtype=complex)
    anchors = np.arange(0, N, block)
    R[anchors] = _companion_roots(Cs[anchors])
    for j in range(1, block):
        pos = anchors + j
        pos = pos[pos < N]
        if pos.size == 0:
            break
        R[pos], _ = _newton_steps(Cs[pos], R[pos - 1], 1)
    FLEXIBILITY_STATS.continued_points += int(N - anchors.size)
    out = np.empty_like(R)
    out[order] = R
    return out


def _separation(R):
    """Distance of each root to the nearest other root of its row (computed in float64)."""
    N, n = R.shape
    if n < 2:
        return np.full(R.shape, np.inf)
    if N <= _SMALL:
        d = np.abs(R[:, :, None].astype(complex) - R[:, None, :].astype(complex))
        d[:, np.arange(n), np.arange(n)] = np.inf
        return d.min(axis=2)
    Re = np.ascontiguousarray(R.real, dtype=float)
    Im = np.ascontiguousarray(R.imag, dtype=float)
    sep2 = np.full(R.shape, np.inf)
    base = np.arange(n)
    for j in range(1, n):
        idx = (base + j) % n
        dr = Re - Re[:, idx]
        di = Im - Im[:, idx]
        dr *= dr
        di *= di
        dr += di
        np.minimum(sep2, dr, out=sep2)
    return np.sqrt(sep2)


def _root_quality(C, Cabs, R, eps=_EPS, max_extra=3):
    """Newton polish, then per-root diagnostics at the polished roots.

    One Newton step for every row, and up to ``max_extra`` more for the rows whose residual
    |f/f'| still exceeds ten times the rounding level.  Returns (R, err, sep, D1, D2): err is the
    first-order root error bound (|f(p)| + 2nε Σ c̄_j |p|^j) / |f'(p)| with c̄_j bounding |c_j|
    plus the coefficient's own evaluation error (Horner's rounding bound γ_2n ≈ 2nε): the exact
    root of the exact polynomial lies within about err of p; sep the distance to the nearest
    other root; D1, D2 the first two derivatives of the polynomial at p.
    """
    n = C.shape[1] - 1
    R, _step = _newton_steps(C, R, 1)
    V = _small_powers(R, n)
    f, D1, D2 = _horner_d(C, R, 2, V=V)
    scale = _horner_cols(Cabs, np.abs(R), V=None if V is None else np.abs(V))
    for _ in range(max_extra):
        with np.errstate(all="ignore"):
            resid = np.abs(f) > 20 * n * eps * scale
        rows = np.nonzero(resid.any(axis=1) & np.isfinite(R).all(axis=1))[0]
        if rows.size == 0:
            break
        Rr, _ = _newton_steps(C[rows], R[rows], 1)
        R[rows] = Rr
        f[rows], D1[rows], D2[rows] = _horner_d(C[rows], Rr, 2)
        scale[rows] = _horner_cols(Cabs[rows], np.abs(Rr))
    return R, _root_error(f, D1, scale, n, eps), _separation(R), D1, D2


def _float_terms(C, Cabs, Nm, xi, *, radiation_dir=None, extra=None, order=None, R0=None,
                 eps=_EPS, shift=None):
    """Per-root residue terms for a batch of rows of equal degree (float mode).

    C (N, n+1): den coefficients, C[:, n] != 0; Cabs (N, n+1): upper bounds of |c| plus the
    coefficient's evaluation error; Nm (N, m+1): numerator coefficients; all in the variable
    x = p − shift (``shift`` (N,) or None for x = p).  ``extra``: (Dv, Nv) coefficient arrays of
    parameter derivatives of den and num (same variable).  ``order``: a permutation along which
    neighbouring rows are close (root continuation); ``R0``: starting roots in x; ``eps``: unit
    roundoff of the float type.

    Returns a dict of (N, n) arrays: p (poles), err (error bound of p), sep, up / amb (side and
    whether it is decided), t (residue d2/d3' e^{ipξ}), terr (its error bound), g / gerr (lists,
    the derivative terms); terms are not yet restricted to the closing side.
    """
    N, m1 = C.shape
    n = m1 - 1
    if R0 is not None:
        R, err, sep, D1, D2 = _root_quality(C, Cabs, R0.astype(C.dtype), eps)
    elif order is not None and N >= 48 and n >= 2:
        block = 64 if N >= 4096 else (32 if N >= 1024 else (16 if N >= 256 else 8))
        R = _continued_roots(C, order, block)
        R, err, sep, D1, D2 = _root_quality(C, Cabs, R, eps)
        redo = ~((sep > 50 * err).all(axis=1) & (err < 1e-8 * (np.abs(R) + 1e-300)).all(axis=1))
        if redo.any():
            ri = np.nonzero(redo)[0]
            out = _root_quality(C[ri], Cabs[ri], _companion_roots(C[ri]), eps)
            for arr, new in zip((R, err, sep, D1, D2), out):
                arr[ri] = new
    else:
        R, err, sep, D1, D2 = _root_quality(C, Cabs, _companion_roots(C), eps)
    if shift is not None:
        u = shift.astype(C.dtype)[:, None]
        p = R + u
        err = err + 2 * eps * (np.abs(u) + np.abs(p))
    else:
        p = R
    im = p.imag
    with np.errstate(all="ignore"):
        margin_k = np.abs(im) / err
    up = im > 0
    amb = ~(margin_k >= 4)
    V = _small_powers(R, n)
    aV = None if V is None else np.abs(V)
    if radiation_dir is not None and amb.any():
        Deta = _horner_cols(radiation_dir, R, V=V)
        with np.errstate(all="ignore"):
            v = -Deta / D1
        vdecided = np.abs(v.imag) > 1e-6 * np.abs(v)
        up = np.where(amb & vdecided, v.imag > 0, up)
        amb = amb & ~vdecided
    N0, N1 = _horner_d(Nm, R, V=V)
    absR = np.abs(R).astype(float)
    nscale = _horner_cols(np.abs(Nm).astype(float), absR, V=aV)
    scale = _horner_cols(Cabs.astype(float), absR, V=aV)
    ex_vals = []
    for Dv, Nv in (extra or ()):
        Dp, dDv = _horner_d(Dv, R, V=V)
        ex_vals.append((Dp, dDv, _horner_cols(Nv, R, V=V)))
    T = _residue_terms_float(p, err, sep, D1, D2, N0, N1, scale, nscale, ex_vals, xi, n, eps)
    T.update(up=up, amb=amb)
    return T


def _root_error(f, D1, scale, n, eps):
    """First-order error bound of a root p: (|f(p)| + 2nε Σ c̄_j |p|^j) / |f'(p)| (inf if undefined)."""
    with np.errstate(all="ignore"):
        err = (2 * n * eps * scale + np.abs(f)) / np.abs(D1)
    return np.where(np.isfinite(err), err, np.inf)


def _residue_terms_float(p, err, sep, D1, D2, N0, N1, scale, nscale, ex_vals, xi, n, eps):
    """Residues d2/d3' e^{ipξ} at the poles, their parameter derivatives and error bounds (the
    formulas of the float mode, from the values of the polynomials at the poles).

    ``ex_vals``: per parameter (∂d3(p), ∂d3'(p), ∂d2(p)); the error of a derivative term is its
    size times the sensitivity err·(3/sep + |d3''/d3'| + |ξ| + 1) to the pole position."""
    absD1 = np.abs(D1)
    with np.errstate(all="ignore"):
        r = N0 / D1
        E = np.exp(1j * xi * p) if xi != 0 else None
        t = r if E is None else r * E
        dr = (N1 * D1 - N0 * D2) / (D1 * D1)
        dt = dr if E is None else dr * E + (1j * xi) * t
        aE = 1.0 if E is None else np.abs(E)
        terr = np.abs(dt) * err + 4 * n * eps * (nscale / absD1 + np.abs(N0) * scale / absD1 ** 2) * aE
        gs, gerrs = [], []
        if ex_vals:
            D1sq = D1 * D1
            sens = err * (3.0 / sep + np.abs(D2 / D1) + abs(xi) + 1.0)
        for Dp, dDv, Np in ex_vals:
            dp = -Dp / D1
            g = (Np + N1 * dp) / D1 - N0 * (dDv + D2 * dp) / D1sq
            if E is not None:
                g = g * E + t * (1j * xi) * dp
            gs.append(g)
            gerrs.append(np.abs(g) * sens)
    return {"p": p, "err": err, "sep": sep, "t": t, "terr": terr, "g": gs, "gerr": gerrs, "n": n,
            "eps": eps}


def _combine_terms(T1, T2, rows):
    """Per root, the better of two evaluations (T2 covers ``rows`` of T1): the one with the
    smaller root-error bound, if both found the same root."""
    T = {k: (v.copy() if isinstance(v, np.ndarray) else ([x.copy() for x in v] if isinstance(v, list) else v))
         for k, v in T1.items()}
    p1 = T1["p"][rows]
    e1 = T1["err"][rows]
    with np.errstate(all="ignore"):
        same = np.abs(T2["p"].astype(complex) - p1) <= 10 * (e1 + T2["err"]) + 1e-12 * np.abs(p1)
    use = same & (T2["err"] < e1) & np.isfinite(T2["p"])
    for k in ("p", "err", "sep", "up", "amb", "t", "terr"):
        sub = T[k][rows]
        sub[use] = T2[k][use]
        T[k][rows] = sub
    for k in ("g", "gerr"):
        for a, b in zip(T[k], T2[k]):
            sub = a[rows]
            sub[use] = b[use]
            a[rows] = sub
    T["eps"] = max(T1["eps"], T2["eps"])
    return T


def _float_sums(T, close_up):
    """Sums over the poles on the closing side and the a-posteriori relative error.

    Returns (S, rel, margin, cancel, extra_sums), margin (N, 2) = (min |Im p|/err, min sep/err);
    rel = inf where a side is undecided, a root is
    not finite, or two roots are closer than 50 times their error bound."""
    n, eps = T["n"], T["eps"]
    p, err, sep = T["p"], T["err"], T["sep"]
    bad = ~np.isfinite(p).all(axis=1) | (sep < 50 * err).any(axis=1) | T["amb"].any(axis=1)
    with np.errstate(all="ignore"):
        margin_k = np.abs(p.imag) / err
        sep_k = sep / err
    margin = np.stack([np.where(np.isfinite(margin_k), margin_k, 0).min(axis=1),
                       np.where(np.isnan(sep_k), 0, sep_k).min(axis=1)], axis=1)
    sel = T["up"] if close_up else ~T["up"]
    t = np.where(sel, T["t"], 0)
    terr = np.where(sel, T["terr"], 0)
    S = t.sum(axis=1)
    absS = np.abs(S)
    with np.errstate(all="ignore"):
        tsum = np.abs(t).sum(axis=1)
        cancel = tsum / absS
        rel = (terr.sum(axis=1) + 4 * n * eps * tsum) / absS
    rel = np.where(np.isfinite(rel), rel, np.inf)
    rel = np.where(bad, np.inf, rel)
    extra_sums = []
    for g, gerr in zip(T["g"], T["gerr"]):
        g = np.where(sel, g, 0)
        gerr = np.where(sel, gerr, 0)
        G = g.sum(axis=1)
        with np.errstate(all="ignore"):
            grel = (gerr.sum(axis=1) + 4 * n * eps * np.abs(g).sum(axis=1)) / np.abs(G)
        grel = np.where(np.isfinite(grel), grel, np.inf)
        rel = np.maximum(rel, grel)
        extra_sums.append(G)
    return S, rel, margin, cancel, extra_sums


def _float_core(C, Cabs, Nm, xi, close_up, *, radiation_dir=None, extra=None, order=None, R0=None,
                eps=_EPS):
    """Residue sums for a batch of rows (see :func:`_float_terms`, :func:`_float_sums`).

    Returns (S, relerr, margin, cancel, extra_sums, R) where K = ±2πi S (relerr = inf: do not
    trust)."""
    T = _float_terms(C, Cabs, Nm, xi, radiation_dir=radiation_dir, extra=extra, order=order,
                     R0=R0, eps=eps)
    S, rel, margin, cancel, ex = _float_sums(T, close_up)
    return S, rel, margin, cancel, ex, T["p"]


# ----------------------------------------------------------------------------- float mode
def _horner_q(B, q):
    """Rows Σ_i B[:, i] q^i for every q: (N, K) from B (K, nq) (Horner; no BLAS call, which
    with a threaded BLAS costs more than it saves at these sizes)."""
    nq = B.shape[1]
    if q.shape[0] <= _SMALL:
        dt = np.result_type(B, q)
        return _powers(q.astype(dt), nq - 1) @ B.T.astype(dt)
    C = np.empty((q.shape[0], B.shape[0]), dtype=np.result_type(B, q))
    C[...] = B[:, nq - 1]
    qc = q[:, None]
    for i in range(nq - 2, -1, -1):
        C *= qc
        C += B[:, i]
    return C


def _float_coeffs(model, name, q, a, alpha_scalar, dtype=complex, want_abs=True, shifted=False,
                  pw=None):
    """(C, Cabs): coefficients in p (or, ``shifted``, in x = p − q/α) of ``name`` at each (q, α)
    point, and a bound of their magnitude plus evaluation error (in the float type ``dtype``:
    complex or clongdouble).  ``pw``: power tables (of q, of α) shared by the calls for a small
    batch (:func:`_point_powers`)."""
    eps = _EPS if np.dtype(dtype) == np.dtype(complex) else _EPS_LD
    q = q.astype(dtype)
    if alpha_scalar is not None:
        B = (model.shifted_polys_float if shifted else model.alpha_polys_float)(name, alpha_scalar, dtype)
        nq = B.shape[1]
        C = _horner_q(B, q)
        if not want_abs:
            return C, None
        Cabs = np.abs(C) + 4 * nq * eps * _horner_q(np.abs(B).astype(float), np.abs(q).astype(float))
        return C, Cabs
    A = model.dense(name, dtype)  # (K, nq, na)
    K_, nq, na = A.shape
    a = a.astype(dtype)
    if q.shape[0] <= _SMALL:
        Vq, Va = pw if pw is not None else _point_powers(model, q, a, dtype)
        Vq, Va = Vq[:, :nq], Va[:, :na]
        C = np.einsum("kij,ni,nj->nk", A, Vq, Va)
        if not want_abs:
            return C, None
        Ca = np.einsum("kij,ni,nj->nk", model.dense_abs(name, dtype), np.abs(Vq), np.abs(Va))
        return C, np.abs(C) + 4 * (nq + na) * eps * Ca
    C = _horner_q(A[:, :, na - 1], q)
    for j in range(na - 2, -1, -1):
        C *= a[:, None]
        C += _horner_q(A[:, :, j], q)
    if not want_abs:
        return C, None
    Aa = np.abs(A).astype(float)
    qa, aa = np.abs(q).astype(float), np.abs(a).astype(float)
    Ca = _horner_q(Aa[:, :, na - 1], qa)
    for j in range(na - 2, -1, -1):
        Ca *= aa[:, None]
        Ca += _horner_q(Aa[:, :, j], qa)
    Cabs = np.abs(C) + 4 * (nq + na) * eps * Ca
    return C, Cabs


def _point_powers(model, q, a, dtype):
    """Power tables of q and α (up to the largest degree of the dense tables) for a small batch."""
    nq, na = model.dense_degrees
    return _powers(q.astype(dtype), nq - 1), _powers(a.astype(dtype), na - 1)


#: rows per chunk in float mode (keeps temporaries in cache)
_CHUNK = 8192


def _group_eval(model, idx, af, q_arr, alpha_arr, xif, close_up, want_q, want_a, radiation,
                dtype=complex, R0=None, rtol=1e-10, dual_basis=True):
    """Float evaluation of one group of points (equal exact p-degree of d3), in chunks.

    Returns arrays aligned with ``idx``: (S, rel, margin, cancel, extra_sums, R); rows whose
    leading coefficient vanishes in floating point get rel = inf.
    """
    eps = _EPS if np.dtype(dtype) == np.dtype(complex) else _EPS_LD
    M = idx.size
    qg = q_arr[idx].astype(complex)
    ag = alpha_arr[idx].astype(float)
    if af is not None:
        polys = model.alpha_polys("d3", af)
        deg = len(polys) - 1
        while deg >= 0 and not polys[deg]:
            deg -= 1
    else:
        deg = len(model.tables["d3"]) - 1
    nex = int(want_q) + int(want_a)
    S = np.zeros(M, dtype=complex)
    rel = np.full(M, np.inf)
    margin = np.zeros((M, 2))
    cancel = np.ones(M)
    ex_all = [np.zeros(M, dtype=complex) for _ in range(nex)]
    R_all = np.full((M, max(deg, 1)), np.nan + 0j)
    if R0 is None:
        keys = (qg.imag, qg.real) if af is not None else (qg.imag, qg.real, ag)
        order = np.lexsort(keys)
    else:
        order = np.arange(M)
    dual = dual_basis and af is not None and af != 0 and R0 is None
    for start in range(0, M, _CHUNK):
        rows = order[start:start + _CHUNK]
        qc, ac = qg[rows], ag[rows]
        pw = _point_powers(model, qc, ac, dtype) if af is None and rows.size <= _SMALL else None
        C, Cabs = _float_coeffs(model, "d3", qc, ac, af, dtype, pw=pw)
        C = C[:, :deg + 1]
        Cabs = Cabs[:, :deg + 1]
        ok = np.nonzero(C[:, deg] != 0)[0]
        if ok.size == 0:
            continue
        qo, ao = qc[ok], ac[ok]
        if pw is not None and ok.size < rows.size:
            pw = (pw[0][ok], pw[1][ok])
        Nm, extra, rdir = _side_inputs(model, qo, ao, af, dtype, deg, want_q, want_a, radiation, pw=pw)
        r = rows[ok]
        T = _float_terms(C[ok], Cabs[ok], Nm, xif, radiation_dir=rdir, extra=extra,
                         order=None if R0 is not None else np.arange(ok.size),
                         R0=None if R0 is None else R0[r], eps=eps)
        S_, rel_, m_, c_, ex_ = _float_sums(T, close_up)
        if dual:
            # second basis x = p − q/α for the rows that failed (poles clustered near s = 0)
            b = np.nonzero(~(rel_ <= rtol) & np.isfinite(T["p"]).all(axis=1))[0]
            if b.size:
                FLEXIBILITY_STATS.shifted_points += int(b.size)
                u = qo[b] / float(af)
                Cs, Csa = _float_coeffs(model, "d3", qo[b], ao[b], af, dtype, shifted=True)
                Ns, exs, rds = _side_inputs(model, qo[b], ao[b], af, dtype, deg, want_q, want_a,
                                            radiation, shifted=True)
                T2 = _float_terms(Cs[:, :deg + 1], Csa[:, :deg + 1], Ns, xif, radiation_dir=rds,
                                  extra=exs, R0=T["p"][b] - u[:, None], eps=eps, shift=u)
                T = _combine_terms(T, T2, b)
                S_, rel_, m_, c_, ex_ = _float_sums(T, close_up)
        S[r], rel[r], margin[r], cancel[r], R_all[r] = S_, rel_, m_, c_, T["p"]
        for a_, e_ in zip(ex_all, ex_):
            a_[r] = e_
    return S, rel, margin, cancel, ex_all, R_all


def _side_inputs(model, q, a, af, dtype, deg, want_q, want_a, radiation, shifted=False, pw=None):
    """Numerator, derivative and radiation-direction coefficient arrays for a chunk."""
    Nm, _ = _float_coeffs(model, "d2", q, a, af, dtype, want_abs=False, shifted=shifted, pw=pw)
    extra = []
    for flag, dn, nn in ((want_q, "d3_dq", "d2_dq"), (want_a, "d3_dalpha", "d2_dalpha")):
        if flag:
            Dv, _ = _float_coeffs(model, dn, q, a, af, dtype, want_abs=False, shifted=shifted, pw=pw)
            Nv, _ = _float_coeffs(model, nn, q, a, af, dtype, want_abs=False, shifted=shifted, pw=pw)
            extra.append((Dv[:, :deg + 1], Nv))
    rdir = None
    # the float path applies the radiation rule only to an undamped model; with damping an
    # undecided side goes to precision mode, which decides it from the damping itself
    if radiation and model.params.undamped:
        Deta, _ = _float_coeffs(model, "d3_deta", q, a, af, dtype, want_abs=False, shifted=shifted)
        rdir = Deta[:, :deg + 1]
    return Nm, extra, rdir


def _alpha_groups(model, alpha_arr):
    """Index groups with a common exact p-degree of d3: (indices, exact α or None)."""
    Npts = alpha_arr.size
    ua = np.unique(alpha_arr)
    if len(ua) <= 64 or len(ua) * 200 <= Npts:
        return [(np.nonzero(alpha_arr == v)[0], Fraction(float(v))) for v in ua]
    p = model.params
    crit = []
    for v in ua:
        f = Fraction(float(v))
        if f == 0 or p.mu_b * f * f == p.eta_s:
            crit.append(v)
    groups = []
    mask_crit = np.isin(alpha_arr, crit) if crit else np.zeros(Npts, bool)
    idx = np.nonzero(~mask_crit)[0]
    if idx.size:
        groups.append((idx, None))
    for v in crit:
        groups.append((np.nonzero(alpha_arr == v)[0], Fraction(float(v))))
    return groups


def _flexibility_float(model, alpha_arr, q_arr, xi, derivative, radiation, rtol, fallback_digits,
                       maxprec, progress):
    """Vectorized float evaluation with automatic fallbacks; flat arrays in, flat arrays out.

    Tier 1: float64 (roots continued along sorted q or companion eigenvalues).  Tier 2, for points
    whose error estimate exceeds ``rtol``: the same in numpy longdouble (64-bit mantissa), Newton
    steps seeded by the float64 roots.  Tier 3: precision mode (acb) at ``fallback_digits``.
    """
    Npts = q_arr.size
    FLEXIBILITY_STATS.float_points += Npts
    want_q = derivative in (True, "both")
    want_a = derivative == "both"
    K = np.zeros(Npts, dtype=complex)
    dKq = np.zeros(Npts, dtype=complex) if want_q else None
    dKa = np.zeros(Npts, dtype=complex) if want_a else None
    rel = np.full(Npts, np.inf)
    rel_final = np.full(Npts, np.inf)
    margin = np.zeros((Npts, 2))
    cancel = np.ones(Npts)
    tier = np.zeros(Npts, dtype=np.int8)
    close_up = xi >= 0
    xif = float(xi)
    sgn = (2j * np.pi) if close_up else (-2j * np.pi)
    roots64 = {}

    def store(gi, S, r_, ex, first):
        K[gi] = sgn * S
        j = 0
        if want_q:
            dKq[gi] = sgn * ex[j]
            j += 1
        if want_a:
            dKa[gi] = sgn * ex[j]
        rel_final[gi] = r_

    for gnum, (idx, af) in enumerate(_alpha_groups(model, alpha_arr)):
        if idx.size == 0:
            continue
        S, r_, m_, c_, ex, R = _group_eval(model, idx, af, q_arr, alpha_arr, xif, close_up,
                                           want_q, want_a, radiation, rtol=rtol)
        store(idx, S, r_, ex, True)
        rel[idx] = r_
        margin[idx] = m_
        cancel[idx] = c_
        tier[idx] = 1
        # tier 2: longdouble for the rows that failed (seeded by their float64 roots)
        bad = np.nonzero(~(r_ <= rtol) & np.isfinite(R).all(axis=1))[0]
        if bad.size and _HAVE_LD:
            sub = idx[bad]
            S2, r2, m2, c2, ex2, _R2 = _group_eval(model, sub, af, q_arr, alpha_arr, xif, close_up,
                                                   want_q, want_a, radiation, dtype=np.clongdouble,
                                                   R0=R[bad], rtol=rtol)
            good = r2 <= rtol
            store(sub[good], S2[good], r2[good], [e[good] for e in ex2], False)
            tier[sub[good]] = 2
            FLEXIBILITY_STATS.longdouble_points += int(bad.size)
    fb = ~(rel_final <= rtol)
    nfb = int(np.count_nonzero(fb))
    if nfb:
        FLEXIBILITY_STATS.fallback_points += nfb
        it = np.nonzero(fb)[0]
        if progress:
            from tqdm import tqdm
            it = tqdm(it, desc="flexibility fallback", leave=False)
        for i in it:
            af = Fraction(float(alpha_arr[i]))
            qc = complex(q_arr[i])
            qg = GaussianRational(Fraction(qc.real), Fraction(qc.imag))
            res = _flexibility_precision(model, af, qg, Fraction(xif), fallback_digits,
                                         derivative, radiation, maxprec)
            if isinstance(res, tuple):
                K[i] = complex(res[0].mid())
                if want_q:
                    dKq[i] = complex(res[1].mid())
                if want_a:
                    dKa[i] = complex(res[2].mid())
            else:
                K[i] = complex(res.mid())
            tier[i] = 3
            rel_final[i] = 10.0 ** -fallback_digits
    info = FlexibilityInfo(rel_error=rel_final, rel_error_float64=rel, fallback=fb,
                           min_im_margin=margin[:, 0], min_separation=margin[:, 1], cancellation=cancel,
                           fallback_digits=fallback_digits, tier=tier)
    return K, dKq, dKa, info


# ----------------------------------------------------------------------------- single point
@dataclasses.dataclass(frozen=True)
class FlexibilityPoint:
    """K(ξ, q), ∂K/∂q and ∂K/∂α at one point, from :func:`flexibility_point`.

    Attributes
    ----------
    K, Kq, Ka : complex
        K and its analytic q- and α-derivatives (Eq. 37 by residues).
    rel_error : float
        Relative error bound of all three: the float tiers' a-posteriori estimate (first-order
        root error bounds, side and separation margins, residue errors, cancellation), or for
        tier 3 the radius of the ball result (10^-digits guaranteed).
    tier : int
        1 float64, 2 numpy longdouble, 3 ball arithmetic (python-flint).
    poles : numpy array of complex
        The poles p_k (float), a seed for the next point of a continuation.
    """

    K: complex
    Kq: complex
    Ka: complex
    rel_error: float
    tier: int
    poles: np.ndarray = dataclasses.field(repr=False, compare=False, default=None)

    @property
    def guarantee(self) -> str:
        return "certified ball" if self.tier == 3 else "a-posteriori estimate"


@dataclasses.dataclass(frozen=True)
class _PointStack:
    """The dense tables of the six polynomials stacked for single-point evaluation: one
    contraction gives every coefficient at (q, α), one matrix product the columns
    [d3, d3', d3'', d2, d2', ∂q d3, ∂q d3', ∂q d2, ∂α d3, ∂α d3', ∂α d2] (ascending in p)."""

    T: np.ndarray      # (L, NQ, NA) complex
    A3: np.ndarray     # |d3 table| (n+1, NQ, NA)
    D: np.ndarray      # (11 (n+1), L) real selection/derivative map
    n: int
    m: int             # degree of d2
    nqa3: int          # nq + na of the d3 table (its evaluation error bound)


def _point_stack(model, dtype=complex) -> _PointStack:
    key = ("_point_stack", np.dtype(dtype).str)
    st = model._dense.get(key)
    if st is not None:
        return st
    tabs = [model.dense(name, dtype) for name in _POLY_NAMES]
    NQ = max(t.shape[1] for t in tabs)
    NA = max(t.shape[2] for t in tabs)
    offs = np.cumsum([0] + [t.shape[0] for t in tabs])
    T = np.zeros((offs[-1], NQ, NA), dtype=dtype)
    for o, t in zip(offs, tabs):
        T[o:o + t.shape[0], :t.shape[1], :t.shape[2]] = t
    n = tabs[0].shape[0] - 1
    m = tabs[1].shape[0] - 1
    A3 = np.zeros((n + 1, NQ, NA), dtype=np.abs(tabs[0]).dtype)
    A3[:, :tabs[0].shape[1], :tabs[0].shape[2]] = np.abs(tabs[0])
    D = np.zeros((11, n + 1, offs[-1]))

    def put(col, poly, der):
        o, size = offs[poly], tabs[poly].shape[0]
        for k in range(der, size):
            fac = 1
            for j in range(der):
                fac *= k - j
            D[col, k - der, o + k] = fac

    for col, (poly, der) in enumerate(((0, 0), (0, 1), (0, 2), (1, 0), (1, 1), (2, 0), (2, 1),
                                       (3, 0), (4, 0), (4, 1), (5, 0))):
        put(col, poly, der)
    st = _PointStack(T, A3, D.reshape(11 * (n + 1), -1).astype(np.abs(tabs[0]).dtype), n, m,
                     tabs[0].shape[1] + tabs[0].shape[2])
    model._dense[key] = st
    return st


def _point_terms(model, af: float, q: complex, seeds=None, dtype=complex):
    """The float residue terms (as :func:`_float_terms`) of K, ∂K/∂q, ∂K/∂α at ONE point, in
    float64 or (``dtype=np.clongdouble``, seeded) longdouble, with a handful of array
    operations: power tables and matrix products instead of Horner rows, the same root polish
    (one Newton step, up to three more while the residual exceeds 20nε·scale), the same error
    bounds (:func:`_root_error`, :func:`_residue_terms_float`).  None if the leading
    coefficient vanishes in floating point."""
    st = _point_stack(model, dtype)
    n = st.n
    eps = _EPS if np.dtype(dtype) == np.dtype(complex) else _EPS_LD
    Vq = _powers(np.array([q], dtype=dtype), st.T.shape[1] - 1)[0]
    Va = _powers(np.array([af], dtype=dtype), st.T.shape[2] - 1)[0]
    c = (st.T @ Va) @ Vq
    if c[n] == 0 or not np.all(np.isfinite(c)):
        return None
    Ca3 = np.abs(c[:n + 1]) + 4 * st.nqa3 * eps * ((st.A3 @ np.abs(Va)) @ np.abs(Vq))
    M = (st.D @ c).reshape(11, n + 1).T
    if seeds is not None and len(seeds) == n and np.all(np.isfinite(seeds)):
        R = np.array(seeds, dtype=dtype)
    else:
        R = _companion_roots(c[None, :n + 1].astype(complex))[0].astype(dtype)
    for it in range(4):
        V = _powers(R, n)
        Y = V @ M[:, :2]
        if it > 0:
            scale = np.abs(V) @ Ca3
            if not np.any(np.abs(Y[:, 0]) > 20 * n * eps * scale):
                break
        with np.errstate(all="ignore"):
            dz = Y[:, 0] / Y[:, 1]
        R = R - np.where(np.isfinite(dz), dz, 0)
    V = _powers(R, n)
    Y = V @ M
    aV = np.abs(V)
    scale = aV @ Ca3
    nscale = aV[:, :st.m + 1] @ np.abs(M[:st.m + 1, 3])
    err = _root_error(Y[:, 0], Y[:, 1], scale, n, eps)
    sep = _separation(R[None])[0]
    T = _residue_terms_float(R, err, sep, Y[:, 1], Y[:, 2], Y[:, 3], Y[:, 4], scale, nscale,
                             [(Y[:, 5], Y[:, 6], Y[:, 7]), (Y[:, 8], Y[:, 9], Y[:, 10])], 0.0, n, eps)
    with np.errstate(all="ignore"):
        margin = np.abs(R.imag) / err
    T = {k: (v[None] if isinstance(v, np.ndarray) else ([x[None] for x in v] if isinstance(v, list) else v))
         for k, v in T.items()}
    T.update(up=(R.imag > 0)[None], amb=(~(margin >= 4))[None])
    return T


def _digits_for(rtol: float) -> int:
    """Digits of the ball-arithmetic tier for a relative tolerance ``rtol``."""
    return max(4, int(math.ceil(-math.log10(rtol))) + 3)


def flexibility_point(params, alpha, q, xi=0, *, rtol=1e-10, seeds=None, min_tier=1,
                      maxprec=DEFAULT_MAXPREC) -> FlexibilityPoint:
    """K(ξ, q), ∂K/∂q, ∂K/∂α at ONE point (α, q), cheaply, with a real error bound (Eq. 37).

    The single-point path of :func:`flexibility` for continuations that need thousands of
    sequential values at ever new α: the coefficients come from the dense (q, α) tables (no
    per-α exact work), the float machinery is the same as the vectorized float mode's (same
    root error bounds, margins and residue error estimate; small batches are evaluated through
    power tables), and so are the fallback tiers: float64 → longdouble → ball arithmetic at
    ``digits(rtol) + 3`` digits, each taken only when the previous tier's estimate exceeds
    ``rtol``.

    Parameters
    ----------
    params : TrackParams
    alpha : real number ≥ 0
        Read as its exact binary value when a float (like the float mode).
    q : real or complex number
    xi : real
    rtol : float
        Accepted relative error of K, ∂K/∂q and ∂K/∂α.
    seeds : array of complex, optional
        Approximate poles (e.g. ``previous.poles``): Newton from them instead of companion
        eigenvalues; if the seeded set fails its checks the eigenvalues are computed anyway.
    min_tier : {1, 2, 3}
        Skip the cheaper tiers (3: go straight to ball arithmetic).

    Returns
    -------
    FlexibilityPoint

    Examples
    --------
    >>> import trackstab_exact as ts
    >>> P = ts.TrackParams.preset("case4").with_damping("1e-6")
    >>> v = ts.flexibility_point(P, 0.4517, 0.05)
    >>> v.tier, v.rel_error < 1e-10
    (1, True)
    >>> abs(v.K - ts.flexibility(P, 0.4517, 0.05)) < 1e-9 * abs(v.K)
    True
    """
    _check_params(params)
    rtol = float(rtol)
    if not (0 < rtol < 1):
        raise ValueError(f"rtol must be in (0, 1), got {rtol!r}")
    if min_tier not in (1, 2, 3):
        raise ValueError(f"min_tier must be 1, 2 or 3, got {min_tier!r}")
    af = float(_exact_real(alpha, "alpha", nonnegative=True, binary_float=True))
    xif = float(_exact_real(xi, "xi", binary_float=True))
    qc = complex(q) if isinstance(q, (int, float, complex, np.number)) else complex(_exact_complex(q, "q"))
    if not (math.isfinite(af) and math.isfinite(qc.real) and math.isfinite(qc.imag)):
        raise ValueError("alpha and q must be finite")
    model = _model(params)
    close_up = xif >= 0
    sgn = (2j * np.pi) if close_up else (-2j * np.pi)
    idx = np.zeros(1, dtype=int)
    q_arr, a_arr = np.array([qc]), np.array([af])
    R = None
    if min_tier <= 2:
        tries = (None,) if seeds is None else (np.asarray(seeds, dtype=complex), None)
        for seed in tries:
            if xif == 0:
                T = _point_terms(model, af, qc, seed)
                if T is None:
                    break
                S, rel, _m, _c, ex = _float_sums(T, close_up)
                R = T["p"]
            else:
                S, rel, _m, _c, ex, R = _group_eval(
                    model, idx, None, q_arr, a_arr, xif, close_up, True, True, False,
                    R0=None if seed is None else seed[None, :], rtol=rtol)
            if min_tier == 1 and rel[0] <= rtol:
                return FlexibilityPoint(complex(sgn * S[0]), complex(sgn * ex[0][0]),
                                        complex(sgn * ex[1][0]), float(rel[0]), 1, R[0])
            if not np.isfinite(R).all():
                R = None
            elif np.isfinite(rel[0]):
                break  # a valid root set whose bound is just too weak: eigenvalues would not help
        if _HAVE_LD and R is not None and np.isfinite(R).all():
            FLEXIBILITY_STATS.longdouble_points += 1
            if xif == 0:
                T = _point_terms(model, af, qc, R, dtype=np.clongdouble)
                S, rel, _m, _c, ex = _float_sums(T, close_up) if T is not None else (None, [np.inf], 0, 0, 0)
            else:
                S, rel, _m, _c, ex, _R2 = _group_eval(model, idx, None, q_arr, a_arr, xif, close_up,
                                                      True, True, False, dtype=np.clongdouble, R0=R,
                                                      rtol=rtol)
            if rel[0] <= rtol:
                return FlexibilityPoint(complex(sgn * S[0]), complex(sgn * ex[0][0]),
                                        complex(sgn * ex[1][0]), float(rel[0]), 2, R[0])
    digits = _digits_for(rtol)
    qg = GaussianRational(Fraction(qc.real), Fraction(qc.imag))
    K, Kq, Ka = _flexibility_precision(model, Fraction(af), qg, Fraction(xif), digits, "both",
                                       False, int(maxprec))
    poles = R[0] if R is not None else None
    return FlexibilityPoint(complex(K.mid()), complex(Kq.mid()), complex(Ka.mid()),
                            10.0 ** -digits, 3, poles)


# ----------------------------------------------------------------------------- public API
def flexibility(params, alpha, q, xi=0, *, digits=None, derivative=False, radiation=False,
                progress=None, rtol=1e-10, return_info=False, maxprec=DEFAULT_MAXPREC):
    """Equivalent flexibility K(ξ, q) of Eq. 37 by residues (Eqs. 36–38, 43).

    Parameters
    ----------
    params : TrackParams
    alpha : number or array
        Velocity ratio α ≥ 0 (Eq. 11).  Float mode: scalar or numpy array broadcastable with q.
    q : number or array
        Laplace frequency (time factor e^{iqτ}); complex allowed (the inverse-Laplace contour runs
        at Im q = −a < 0).
    xi : real
        Position ξ relative to the mass.  ξ ≥ 0 closes the contour in the upper half p-plane,
        ξ < 0 in the lower one.
    digits : int or None
        None → float mode (numpy, complex results); an int → precision mode, python-flint
        ``acb`` balls whose radius guarantees ``digits`` significant digits.
    derivative : False, True or "both"
        True → (K, ∂K/∂q); "both" → (K, ∂K/∂q, ∂K/∂α), analytic from the residues
        (dp_k/dq = −∂_q d3/∂_p d3 at p_k).
    radiation : bool
        Assign poles on the real axis to the half plane they move to under vanishing positive
        damping (see the module docstring).  Without it such a pole raises
        :class:`PoleOnRealAxisError`.
    progress : bool or None
        tqdm bar (None: the session default, see :mod:`trackstab_exact.progress`) over the points recomputed in precision mode (float mode) or over q (precision).
    rtol : float
        Float mode: points whose a-posteriori relative error estimate exceeds ``rtol`` are
        recomputed in precision mode (``fallback_digits`` = digits of rtol + 3).
    return_info : bool
        Float mode: also return a :class:`FlexibilityInfo`.
    maxprec : int
        Cap of the working precision (bits) in precision mode.

    Notes
    -----
    Float mode reads float α, q exactly as binary numbers (the fallback evaluates at the same
    binary value); precision mode reads floats through their shortest repr (0.1 → 1/10), like
    every other exact input.
    """
    _check_params(params)
    progress = _resolve_progress(progress)
    if derivative not in (False, True, "both"):
        raise ValueError(f"derivative must be False, True or 'both', got {derivative!r}")
    xi_f = _exact_real(xi, "xi", binary_float=digits is None)
    model = _model(params)
    if digits is not None:
        digits = _check_digits(digits)
        maxprec = int(maxprec)
        a_scalar = np.ndim(alpha) == 0
        q_scalar = np.ndim(q) == 0
        if a_scalar and q_scalar:
            a = _exact_real(alpha, "alpha", nonnegative=True)
            qq = _exact_complex(q, "q")
            return _balls(_flexibility_precision(model, a, qq, xi_f, digits, derivative, radiation, maxprec),
                          digits)
        A = np.asarray(alpha, dtype=object)
        Q = np.asarray(q, dtype=object)
        A, Q = np.broadcast_arrays(A, Q)
        out = []
        it = list(zip(A.ravel(), Q.ravel()))
        if progress:
            from tqdm import tqdm
            it = tqdm(it, desc="flexibility", leave=False)
        for a_, q_ in it:
            a = _exact_real(a_, "alpha", nonnegative=True)
            qq = _exact_complex(q_, "q")
            out.append(_balls(_flexibility_precision(model, a, qq, xi_f, digits, derivative, radiation,
                                                     maxprec), digits))
        return out
    # float mode
    rtol = float(rtol)
    if not (0 < rtol < 1):
        raise ValueError(f"rtol must be in (0, 1), got {rtol!r}")
    fallback_digits = _digits_for(rtol)
    scalar_out = np.ndim(alpha) == 0 and np.ndim(q) == 0
    try:
        A = np.asarray(alpha, dtype=float)
    except (TypeError, ValueError):
        A = np.asarray([float(_exact_real(x, "alpha")) for x in np.ravel(alpha)]).reshape(np.shape(alpha))
    if not np.all(np.isfinite(A)):
        raise ValueError("alpha must be finite")
    if np.any(A < 0):
        raise ValueError("alpha must be >= 0")
    try:
        Q = np.asarray(q, dtype=complex)
    except (TypeError, ValueError):
        Q = np.asarray([complex(_exact_complex(x, "q")) for x in np.ravel(q)]).reshape(np.shape(q))
    if not np.all(np.isfinite(Q)):
        raise ValueError("q must be finite")
    A, Q = np.broadcast_arrays(A, Q)
    shape = Q.shape
    K, dKq, dKa, info = _flexibility_float(model, A.ravel(), Q.ravel(), float(xi_f), derivative,
                                           radiation, rtol, fallback_digits, int(maxprec), progress)

    def shaped(x):
        if scalar_out:
            return complex(x[0])
        return x.reshape(shape)

    if derivative is True:
        res = (shaped(K), shaped(dKq))
    elif derivative == "both":
        res = (shaped(K), shaped(dKq), shaped(dKa))
    else:
        res = shaped(K)
        if not scalar_out:
            res = FlexibilityValues(res, params=params, alpha=A.reshape(shape) if np.ndim(alpha) else float(A.flat[0]),
                                    q=Q.reshape(shape), xi=float(xi_f))
    if return_info:
        info = dataclasses.replace(info, rel_error=info.rel_error.reshape(shape),
                                   rel_error_float64=info.rel_error_float64.reshape(shape),
                                   fallback=info.fallback.reshape(shape),
                                   min_im_margin=info.min_im_margin.reshape(shape),
                                   min_separation=info.min_separation.reshape(shape),
                                   cancellation=info.cancellation.reshape(shape),
                                   tier=info.tier.reshape(shape))
        return res, info
    return res


def _balls(res, digits):
    """Precision-mode results as balls that print the digits they certify."""
    if isinstance(res, tuple):
        return tuple(certified(x, digits) for x in res)
    return certified(res, digits)


def residue_integral(num, den, xi=0, *, digits=None, radiation_dir=None, rtol=1e-10,
                     maxprec=DEFAULT_MAXPREC):
    """∫_{−∞}^{∞} num(p)/den(p) e^{ipξ} dp by residues at the zeros of ``den``.

    Parameters
    ----------
    num, den : sequences of coefficients (ascending powers of p)
        Float mode: each entry a scalar or numpy array (a batch; all broadcast together).
        Precision mode: numbers convertible to ``acb`` (exact inputs are exact; ``acb`` balls keep
        their radius).  Requires deg num ≤ deg den − 2 (or ξ ≠ 0 and deg num ≤ deg den − 1).
    xi : real
        ξ ≥ 0 closes in the upper half plane, ξ < 0 in the lower one.
    digits : int or None
        None → float mode (complex / complex array); int → an ``acb`` ball with ``digits`` digits.
    radiation_dir : sequence of coefficients or None
        ∂den/∂η along a damping direction: a pole on the real axis goes to the side of
        Im(−∂_η den/∂_p den) > 0.  Without it such a pole raises :class:`PoleOnRealAxisError`.

    rtol : float
        Float mode: points whose a-posteriori error estimate exceeds ``rtol`` are recomputed in
        precision mode, reading the float coefficients as exact binary numbers (the result is
        then the integral for exactly those coefficients).

    Returns
    -------
    complex, ndarray or acb.
    """
    xi_f = _exact_real(xi, "xi", binary_float=digits is None)
    if len(den) < 2:
        raise ValueError("den must have degree >= 1")
    if digits is not None:
        digits = _check_digits(digits)
        maxprec = int(maxprec)
        close_up = xi_f >= 0

        def attempt(prec, bits):
            def conv(cs, name):
                out = []
                for j, c in enumerate(cs):
                    if isinstance(c, (acb, arb)):
                        out.append(acb(c))
                    else:
                        out.append(_acb_from_gauss(_exact_complex(c, f"{name}[{j}]")))
                return out

            dc = conv(den, "den")
            nc = conv(num, "num")
            while dc and dc[-1].is_zero():
                dc.pop()
            while nc and nc[-1].is_zero():
                nc.pop()
            if len(dc) < 2:
                raise ValueError("den has degree < 1")
            if dc[-1].contains(0):
                raise _NeedPrecision()
            dd = len(dc) - 1
            nd = len(nc) - 1
            if nd > dd - 2 and not (xi_f != 0 and nd <= dd - 1):
                raise ValueError(f"deg num = {nd} too large for deg den = {dd}: the integral does not converge")
            D = acb_poly(dc)
            Nn = acb_poly(nc) if nc else acb_poly([0])
            real_poly = all(c.imag.is_zero() for c in dc)
            Rd = acb_poly(conv(radiation_dir, "radiation_dir")) if radiation_dir is not None else None
            roots, sides, _dD = _roots_and_sides(D, prec, maxprec, None, want=1 if close_up else -1,
                                                 real_poly=real_poly, radiation=Rd is not None,
                                                 direction_poly=Rd)
            xa = arb(_fmpq(xi_f)) if xi_f != 0 else None
            S = _residue_terms(Nn, D, roots, sides, xa, close_up)
            two_pi_i = acb(0, 2) * arb.pi()
            K = two_pi_i * S if close_up else -two_pi_i * S
            if not _acb_ok(K, bits):
                raise _NeedPrecision(prec + max(32, bits - max(K.rel_accuracy_bits(), 0)))
            return K

        return _precision_loop(attempt, digits, maxprec)
    # float mode
    rtol = float(rtol)
    if not (0 < rtol < 1):
        raise ValueError(f"rtol must be in (0, 1), got {rtol!r}")
    fallback_digits = max(4, int(math.ceil(-math.log10(rtol))) + 3)
    arrs = [np.asarray(c, dtype=complex) for c in list(num) + list(den)]
    if radiation_dir is not None:
        arrs += [np.asarray(c, dtype=complex) for c in radiation_dir]
    b = np.broadcast_arrays(*arrs)
    shape = b[0].shape
    flat = [x.ravel() for x in b]
    nn = len(num)
    nd = len(den)
    Nm = np.stack(flat[:nn], axis=1) if nn else np.zeros((flat[0].size, 1), complex)
    C = np.stack(flat[nn:nn + nd], axis=1)
    Rd = np.stack(flat[nn + nd:], axis=1) if radiation_dir is not None else None
    for x in flat:
        if not np.all(np.isfinite(x)):
            raise ValueError("coefficients must be finite")
    Npts = C.shape[0]
    out = np.zeros(Npts, dtype=complex)
    close_up = xi_f >= 0
    sgn = (2j * np.pi) if close_up else (-2j * np.pi)
    # group rows by their exact degree
    nz = C != 0
    degs = np.where(nz.any(axis=1), nd - 1 - np.argmax(nz[:, ::-1], axis=1), -1)
    ndeg_rows = np.where((Nm != 0).any(axis=1), Nm.shape[1] - 1 - np.argmax((Nm != 0)[:, ::-1], axis=1), -1)
    for d in np.unique(degs):
        idx = np.nonzero(degs == d)[0]
        if d < 1:
            raise ValueError("den has degree < 1")
        if np.any(ndeg_rows[idx] > d - 2) and not (xi_f != 0 and np.all(ndeg_rows[idx] <= d - 1)):
            raise ValueError("deg num too large for deg den: the integral does not converge")
        Cd = C[idx, :d + 1]
        S, r_, _m, _c, _, _R = _float_core(Cd, np.abs(Cd), Nm[idx], float(xi_f), close_up,
                                           radiation_dir=None if Rd is None else Rd[idx, :d + 1])
        out[idx] = sgn * S
        # points whose estimate exceeds rtol: precision mode with the float coefficients as exact
        for i in idx[~(r_ <= rtol)]:
            FLEXIBILITY_STATS.fallback_points += 1
            v = residue_integral(
                [_gauss_binary(x) for x in Nm[i]], [_gauss_binary(x) for x in C[i, :d + 1]], xi_f,
                digits=fallback_digits, maxprec=maxprec,
                radiation_dir=None if Rd is None else [_gauss_binary(x) for x in Rd[i, :d + 1]])
            out[i] = complex(v.mid())
    if shape == ():
        return complex(out[0])
    return out.reshape(shape)
