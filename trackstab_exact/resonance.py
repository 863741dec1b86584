"""Critical velocities of a moving force, exactly (Sec. 3.3), and the finite-beam modal picture (Sec. 3.4).

A moving constant force resonates when the undamped steady-state determinant
``d3st(p; α)`` (Eqs. 50–57 with ηp = ηb = ηf = 0) has a double real root ``p > 0``.
Undamped, ``d3st`` is a polynomial ``F(p̄, ᾱ)`` with rational coefficients in
``p̄ = p²`` (degree 4) and ``ᾱ = α²`` (degree 3) — the generated table ``F_undamped`` —
and ``d3st(p; α) = det(S(p) − α²p² M)`` with the finite-beam matrices of Eq. 67.  Two
independent routes compute the resonant pairs ``(α, p)``:

Exact route (:func:`critical_velocities`)
    Eliminate ``p̄`` from ``F = ∂F/∂p̄ = 0`` with an exact resultant (python-flint), factor it
    over ℤ, drop what does not belong to a finite double root, isolate the positive real
    roots ``ᾱ`` with certified enclosures (Arb), recover ``p̄`` from the last polynomial of a
    pseudo-remainder sequence (exact coefficients, ball evaluation), keep ``p̄ > 0`` and
    raise the working precision until every number is certified to the requested digits and
    all enclosures are disjoint.  Kind and branch come from the modal picture evaluated at
    the certified point (below).

Modal route (:func:`modal_critical_velocities`)
    The three dispersion branches ``ϖ_k(p)²`` are the roots of the cubic ``det(S(p) − ϖ²M)``
    (Eq. 68, generated ``modal_cubic``); ``α_k(p) = ϖ_k(p)/p``; the stationary points of
    ``α_k`` over ``p > 0`` are found by a float scan and refined in mpmath; local minima are
    critical velocities (CV), local maxima false critical velocities (FCV).  It shares no
    algebra with the exact route beyond the generated coefficients, so the tests use it as
    the cross-check.

How the count 1, 3, 5 arises
----------------------------
Write ``E(p, λ) = det(S(p) − λM) = e3 Π_k (λ − λ_k(p))`` with ``e3 = −4 μs μb < 0``.

1. *Three positive, distinct branches.*  ``S(p)`` becomes a symmetric tridiagonal (Jacobi)
   matrix after dividing its first row by 4, with the non-zero off-diagonals ``−κp, −κb``;
   so the three roots ``λ_1(p) < λ_2(p) < λ_3(p)`` are real and always distinct: the branches
   never cross.  At ``p = 0`` the quadratic form is ``κp(w−v)² + κb(v−u)² + u²`` > 0, so
   all ``λ_k(0) > 0``.  They stay positive for every ``p`` iff ``det S(p) = E(p, 0)`` has no
   root ``p > 0`` ("statically stable"; with an axial compression ``ηN`` above the buckling
   limit a band of ``p`` has ``λ_1 < 0`` and the moving-force problem is meaningless —
   :func:`critical_velocities` raises ``ValueError`` then).
2. *Ends of the branches.*  As ``p → 0`` every ``α_k = ϖ_k/p → ∞``.  As ``p → ∞`` the beam
   branch ``ϖ_3 ≈ p²/2`` so ``α_3 → ∞``; the sleeper branch tends to a constant so its
   ``α → 0``; the ballast branch tends to a constant too (``ηs = 0``, ``α → 0``) or grows like
   ``√(ηs/μb) p`` with ``α² = ηs/μb + (κb + 1)/(μb p²) + …`` (``ηs > 0``), i.e. ``α`` decreases
   to ``α∞ = √(ηs/μb)`` from above.  Hence (generic, simple stationary points) branch 3
   has an odd number of stationary points, branches 1 and 2 an even number, and on every
   branch they alternate min, max, min, … in increasing ``p`` starting with a minimum.
3. *Counting roots.*  For fixed ``α`` let ``N(α)`` be the number of positive roots ``p̄`` of
   ``F(·, ᾱ)`` (intersections of the line ``ϖ = αp`` with the branches).  ``F`` has degree 4
   in ``p̄``, so ``N ≤ 4``.  ``N(0+) = 2`` (``ηs = 0``: one crossing each on branches 1, 2) or 1
   (``ηs > 0``), ``N(∞) = 4``; ``N`` jumps by +2 as ``α`` passes a local minimum of some
   ``α_k`` (a CV), by −2 at a local maximum (an FCV), and by +1 at ``α∞`` where the leading
   coefficient ``μs ᾱ (μb ᾱ − ηs)`` of ``F`` in ``p̄`` vanishes (a root passes through
   ``p̄ = ∞``).  So ``#CV = #FCV + 1`` and, because ``N`` stays within
   {1, 3} below ``α∞`` and {2, 4} above it, the kinds alternate ``CV, FCV, CV, …`` when sorted
   by ``α``: there is an odd number of resonances, 1, 3, 5, …
4. *At most five.*  The paper states the bound 5 (its Sec. 3.3 argument is for
   ``ηN = ηs = 0``).  The algebra here bounds the count only by the degree of the relevant
   factor of the resultant (10 for ``ηs = 0``, 12 for ``ηs > 0``; the two lines ``ᾱ = 0`` and
   ``μb ᾱ = ηs`` are the leading coefficient, double roots "at infinity"), and some positive
   roots ``ᾱ`` belong to double roots with ``p̄ < 0`` (no resonance).  Over ~2 000 random
   admissible parameter sets (Table 2 ranges, ηN in [−0.3, 0.3]; the benchmark's 100 and the
   hypothesis samples of the tests among them) no count other than 1, 3, 5 occurred; :func:`critical_velocities` checks the count and the alternation
   and raises :class:`ResonanceCountError` with the details if either ever fails.

Kind and branch at a certified point
------------------------------------
At a resonance ``(α, p)`` the value ``λ* = α²p²`` is one root ``λ_k(p)`` of the modal cubic;
``k`` is ``1 +`` the number of the two other roots (from the deflated quadratic, in balls)
below ``λ*``.  With ``φ(p) = α²p² − λ_k(p)``, ``d3st(p) = e3 φ(p) Π_{j≠k}(α²p² − λ_j(p))``; at
a minimum of ``α_k`` (CV) ``φ'' < 0``, so ``sign ∂²F/∂p̄² = sign d3st'' = (−1)^(3−k)`` exactly
at a CV and the opposite sign at an FCV.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction

import flint
import mpmath
import numpy as np

from trackstab_exact import _generated as gen
from trackstab_exact.guards import require_static_stability
from trackstab_exact.params import TrackParams
from trackstab_exact.results import TableMixin

__all__ = [
    "Resonance",
    "ResonanceTable",
    "ResonanceCountError",
    "critical_velocities",
    "modal_critical_velocities",
    "dispersion_branches",
    "alpha_branches",
    "static_stability_limit_ok",
    "resonance_agreement",
]

_LOG2_10 = math.log2(10)


class ResonanceCountError(RuntimeError):
    """The algebra found a number of resonances other than 1, 3, 5, or they do not alternate.

    ``details`` holds the pairs found (list of dicts) and the reason.
    """

    def __init__(self, message: str, details: dict):
        super().__init__(message)
        self.details = details


class DegenerateResonanceError(ResonanceCountError):
    """Non-generic parameters: a triple root of d3st, or two resonances at the same α."""


# ----------------------------------------------------------------------------- results
@dataclass(frozen=True)
class Resonance:
    """One resonant pair of the undamped moving force.

    Attributes
    ----------
    alpha : mpmath.mpf
        Critical velocity ratio α = v/v_ref (Eq. 10).
    p : mpmath.mpf
        Wavenumber of the double root of d3st (Sec. 3.3).
    kind : str
        ``"CV"`` (local minimum of α_k(p): a critical velocity) or ``"FCV"`` (local maximum:
        a false critical velocity), Sec. 3.4.
    branch : int
        Dispersion branch ϖ_k (1, 2, 3 from the lowest) the tangency lies on; the paper's
        CV1/CV2/CV3 subscript.
    alpha_err, p_err : mpmath.mpf or None
        Certified bounds on |true − value| (exact route); ``None`` for the modal route.
    """

    alpha: mpmath.mpf
    p: mpmath.mpf
    kind: str
    branch: int
    alpha_err: mpmath.mpf | None = None
    p_err: mpmath.mpf | None = None

    @property
    def label(self) -> str:
        """The paper's label: ``CV1``, ``CV2``, ``CV3`` (subscript = branch) or ``FCV``."""
        return f"CV{self.branch}" if self.kind == "CV" else "FCV"

    @property
    def frequency(self) -> mpmath.mpf:
        """ϖ = α p, the natural frequency the force excites (Eq. 69)."""
        return self.alpha * self.p


@dataclass(frozen=True)
class ResonanceTable(TableMixin):
    """The sorted resonant pairs (α, p) of the undamped moving force (Sec. 3.3, Table 3).

    Iterable, indexable; ``print(table)`` gives an aligned table, ``to_records()``,
    ``to_frame()`` (pandas) and ``to_csv(path)`` the rows.

    Attributes
    ----------
    params : TrackParams
    resonances : tuple of Resonance
        Sorted by α (ascending).
    digits : int
        Significant digits of every α and p.
    method : str
        ``"exact"`` (resultant, certified) or ``"modal"`` (Sec. 3.4 scan, uncertified).
    prec : int
        Final working precision in bits.
    scaling : PhysicalScaling or None
        If set (see :meth:`with_scaling`), the records include v in m/s and km/h.
    """

    params: TrackParams
    resonances: tuple
    digits: int
    method: str
    prec: int
    scaling: object = field(default=None, compare=False)

    def __len__(self):
        return len(self.resonances)

    def __iter__(self):
        return iter(self.resonances)

    def __getitem__(self, i):
        return self.resonances[i]

    @property
    def table_title(self) -> str:  # type: ignore[override]
        return (f"Critical velocities of a moving force ({self.method} route, {self.digits} digits; "
                f"damping ignored) for {self.params}")

    @property
    def alphas(self) -> tuple:
        return tuple(r.alpha for r in self.resonances)

    @property
    def kinds(self) -> tuple:
        return tuple(r.kind for r in self.resonances)

    @property
    def branches(self) -> tuple:
        return tuple(r.branch for r in self.resonances)

    def with_scaling(self, scaling) -> "ResonanceTable":
        """A copy whose records add v = α v_ref in m/s and km/h (``scaling``: a PhysicalScaling)."""
        return ResonanceTable(self.params, self.resonances, self.digits, self.method, self.prec, scaling)

    def to_records(self) -> list[dict]:
        rows = []
        for i, r in enumerate(self.resonances, 1):
            row = {"#": i, "label": r.label, "kind": r.kind, "branch": r.branch,
                   "alpha": mpmath.nstr(r.alpha, self.digits, min_fixed=-6, max_fixed=12, strip_zeros=False),
                   "p": mpmath.nstr(r.p, self.digits, min_fixed=-6, max_fixed=12, strip_zeros=False)}
            if self.scaling is not None:
                with mpmath.workdps(self.digits + 10):
                    v = r.alpha * self.scaling.v_ref
                    row["v [m/s]"] = mpmath.nstr(v, min(self.digits, 12))
                    row["v [km/h]"] = mpmath.nstr(v * mpmath.mpf("3.6"), min(self.digits, 12))
            rows.append(row)
        return rows


# ------------------------------------------------------------------ input checking
def _check_digits(digits) -> int:
    if isinstance(digits, bool) or not isinstance(digits, (int, np.integer)):
        raise ValueError(f"digits must be an integer, got {digits!r}")
    digits = int(digits)
    if not 1 <= digits <= 5000:
        raise ValueError(f"digits must be between 1 and 5000, got {digits}")
    return digits


def _check_params(params) -> TrackParams:
    if not isinstance(params, TrackParams):
        raise ValueError(f"params must be a TrackParams, got {type(params).__name__}")
    return params


# --------------------------------------------------------------- exact polynomials
def _fq(c) -> flint.fmpq:
    c = Fraction(c)
    return flint.fmpq(c.numerator, c.denominator)


def _F_rows(params: TrackParams) -> list[flint.fmpq_poly]:
    """F(p̄, ᾱ) as rows j (power of p̄) of fmpq_poly in ᾱ (generated ``F_undamped``)."""
    table = gen.F_undamped(*params.as_tuple())
    return [flint.fmpq_poly([_fq(c) for c in row]) for row in table]


def _trim(A: list) -> list:
    A = list(A)
    while A and A[-1].is_zero():
        A.pop()
    return A


def _x_derivative(A: list) -> list:
    return _trim([A[j] * j for j in range(1, len(A))])


def _primitive(A: list) -> list:
    """Divide a polynomial in x with fmpq_poly coefficients by its rational content."""
    A = _trim(A)
    if not A:
        return A
    den = 1
    for c in A:
        den = math.lcm(den, int(c.denom()))
    Z = [flint.fmpz_poly([int(x) for x in (c * den).numer().coeffs()]) if not c.is_zero()
         else flint.fmpz_poly([]) for c in A]
    g = 0
    for z in Z:
        if not z.is_zero():
            g = math.gcd(g, int(z.content()))
    return [flint.fmpq_poly(z) / g for z in Z]


def _prem(A: list, B: list) -> list:
    """Pseudo-remainder of A by B in x (coefficients in ℚ[ᾱ]): lc(B)^(m−n+1) A mod B."""
    A, B = _trim(A), _trim(B)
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
        R = _trim(R)
        e -= 1
    if e > 0:
        R = [c * b ** e for c in R]
    return _trim(R)


def _poly_x_at(A: list, a0: flint.fmpq) -> flint.fmpq_poly:
    """Specialize a polynomial in x with coefficients in ℚ[ᾱ] at a rational ᾱ."""
    return flint.fmpq_poly([c(a0) for c in A]) if A else flint.fmpq_poly([])


def _to_fmpz_poly(q: flint.fmpq_poly) -> flint.fmpz_poly:
    return flint.fmpz_poly([int(x) for x in (q * q.denom()).numer().coeffs()]) if not q.is_zero() \
        else flint.fmpz_poly([])


def _arb_poly(q: flint.fmpq_poly) -> flint.arb_poly:
    return flint.arb_poly([flint.arb(c) for c in q.coeffs()])


def _eval_x(A: list, x, a):
    """Evaluate Σ_j A[j](a) x^j with balls (Horner in x)."""
    acc = flint.arb(0)
    for c in reversed(A):
        acc = acc * x + _arb_poly(c)(a)
    return acc


# ---- Euclid over the number field ℚ[t]/(g) (fallback for non-generic factors)
def _kinv(u: flint.fmpq_poly, g: flint.fmpq_poly) -> flint.fmpq_poly:
    d, s, _ = u.xgcd(g)
    if d.is_zero() or d.degree() != 0:  # pragma: no cover - g irreducible, u ≠ 0 mod g
        raise ArithmeticError("element not invertible modulo an irreducible factor")
    return s / d


def _krem(A: list, B: list, g) -> list:
    A = _trim([c % g for c in A])
    inv = _kinv(B[-1], g)
    while len(A) >= len(B):
        f = (A[-1] * inv) % g
        s = len(A) - len(B)
        for i, b in enumerate(B):
            A[s + i] = (A[s + i] - f * b) % g
        A.pop()
        A = _trim(A)
    return A


def _kgcd(A: list, B: list, g) -> list:
    """Monic gcd of A, B in K[x], K = ℚ[t]/(g) (g irreducible)."""
    A = _trim([c % g for c in A])
    B = _trim([c % g for c in B])
    while B:
        A, B = B, _krem(A, B, g)
    inv = _kinv(A[-1], g)
    return [(c * inv) % g for c in A]


class _Undecided(Exception):
    """Enclosures too wide to decide a sign or separate roots: raise the precision."""


@dataclass
class _System:
    """Exact data of one parameter set (everything independent of the working precision)."""

    params: TrackParams
    X: list            # F rows in p̄, coefficients fmpq_poly in ᾱ
    dX: list           # ∂F/∂p̄
    ddX: list          # ∂²F/∂p̄²
    sources: list      # list of (kind, data) describing where the resonances come from
    factor_info: list  # (degree, multiplicity, role) per factor of the resultant


def _eliminant(X: list, dX: list) -> flint.fmpq_poly:
    """Res_p̄(F, ∂F/∂p̄) as a polynomial in ᾱ (exact)."""
    ctx = flint.fmpq_mpoly_ctx.get(("x", "a"), "lex")
    terms = {}
    for j, c in enumerate(X):
        for k, v in enumerate(c.coeffs()):
            if v != 0:
                terms[(j, k)] = v
    Fm = ctx.from_dict(terms)
    R = Fm.resultant(Fm.derivative("x"), "x")
    d = R.to_dict()
    if not d:
        raise DegenerateResonanceError(
            "the resultant of d3st and ∂d3st/∂p̄ vanishes identically (d3st has a repeated factor)",
            {"params": None})
    coeffs = [flint.fmpq(0)] * (max(k[1] for k in d) + 1)
    for (_, k), c in d.items():
        coeffs[k] = c
    return flint.fmpq_poly(coeffs)


def _build_system(params: TrackParams, *, force_field_gcd: bool = False) -> _System:
    X = _F_rows(params)
    dX = _x_derivative(X)
    ddX = _x_derivative(dX)
    R = _eliminant(X, dX)
    _, facs = R.factor()
    lc = X[-1] if not X[-1].is_zero() else None
    # pseudo-remainder sequence F, F', R1, ..., down to degree ≤ 1 in p̄
    chain = [X, dX]
    while len(chain[-1]) - 1 > 1:
        nxt = _primitive(_prem(chain[-2], chain[-1]))
        if not nxt:
            break
        chain.append(nxt)
    last = chain[-1]
    generic_ok = len(last) == 2
    sources, info = [], []
    for g, e in facs:
        g = g / g.leading_coefficient()
        if g.degree() == 1 and g.coeffs()[0] == 0:
            info.append((1, e, "alpha=0 (leading coefficient)"))
            continue
        if lc is not None and (lc % g).is_zero():
            # a leading-coefficient line μb ᾱ = ηs: double roots there only if the exact gcd says so
            r = -g.coeffs()[0]
            A0 = _poly_x_at(X, r)
            A1 = _poly_x_at(dX, r)
            G = A0.gcd(A1)
            info.append((1, e, "leading coefficient" + (" + double root" if G.degree() > 0 else "")))
            if G.degree() > 0 and r > 0:
                sources.append(("rational", (r, G)))
            continue
        leads_ok = not force_field_gcd and generic_ok and e == 1 and all(not (el[-1] % g).is_zero() for el in chain[1:])
        if leads_ok:
            info.append((g.degree(), e, "generic"))
            sources.append(("generic", (g, last[1], last[0])))
        else:
            G = _kgcd(X, dX, g)
            info.append((g.degree(), e, f"number-field gcd of degree {len(G) - 1}"))
            if len(G) == 1:
                continue
            sources.append(("field", (g, G)))
    return _System(params, X, dX, ddX, sources, info)


def _positive_real_roots(poly: flint.fmpq_poly) -> list:
    """Certified real roots > 0 of a squarefree rational polynomial, as arb at ctx.prec."""
    out = []
    z = _to_fmpz_poly(poly)
    for r, m in z.complex_roots():
        if not r.imag.is_zero():
            continue
        x = r.real
        if x > 0:
            out.append((x, m))
        elif not x < 0:
            raise _Undecided("sign of a real root")
    return out


def _points_at_prec(S: _System) -> list:
    """All double roots (ᾱ, p̄) with ᾱ > 0, p̄ > 0 as arb balls at the current ctx.prec."""
    pts = []
    for kind, data in S.sources:
        if kind == "generic":
            g, u, v = data
            up, vp = _arb_poly(u), _arb_poly(v)
            for a0, m in _positive_real_roots(g):
                uu = up(a0)
                if uu.contains(0):
                    raise _Undecided("p̄ denominator")
                x0 = -vp(a0) / uu
                if x0 > 0:
                    pts.append((a0, x0))
                elif not x0 < 0:
                    raise _Undecided("sign of p̄")
        elif kind == "field":
            g, G = data
            if len(G) > 2:
                raise DegenerateResonanceError(
                    "two double roots of d3st share one α, or d3st has a triple root: "
                    "non-generic parameters", {"params": str(S.params), "gcd_degree": len(G) - 1})
            c0 = _arb_poly(G[0])
            for a0, m in _positive_real_roots(g):
                x0 = -c0(a0)
                if x0 > 0:
                    pts.append((a0, x0))
                elif not x0 < 0:
                    raise _Undecided("sign of p̄")
        else:  # rational ᾱ on a leading-coefficient line
            r, G = data
            if G.gcd(G.derivative()).degree() > 0:
                raise DegenerateResonanceError(
                    "d3st has a triple root at α = √(ηs/μb): non-generic parameters",
                    {"params": str(S.params)})
            a0 = flint.arb(r)
            for x0, m in _positive_real_roots(G):
                pts.append((a0, x0))
    return pts


def _label(S: _System, P_arb: tuple, a0, x0) -> tuple[int, str]:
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
        raise _Undecided("modal discriminant")
    sq = disc.sqrt()
    mus = ((-b + sq) / (2 * e3), (-b - sq) / (2 * e3))
    below = 0
    for mu in mus:
        if mu < lam:
            below += 1
        elif not mu > lam:
            raise _Undecided("branch ordering")
    k = 1 + below
    fxx = _eval_x(S.ddX, x0, a0)
    if fxx.contains(0):
        raise _Undecided("curvature sign")
    s = 1 if fxx > 0 else -1
    kind = "CV" if s == (-1) ** (3 - k) else "FCV"
    return k, kind


def _round_sig(v: Fraction, digits: int) -> tuple[int, int]:
    """(n, e) with v ≈ n·10^e rounded half-even, 10^(digits−1) ≤ n < 10^digits (v > 0)."""
    e10 = len(str(v.numerator)) - len(str(v.denominator))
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


def _arb_fraction_bounds(x: flint.arb) -> tuple[Fraction, Fraction]:
    m, e = x.mid().man_exp()
    r, re = x.rad().man_exp()
    m, e, r, re = int(m), int(e), int(r), int(re)
    mid = Fraction(m) * (Fraction(2) ** e)
    rad = Fraction(r) * (Fraction(2) ** re)
    return mid - rad, mid + rad


def _certified_decimal(x: flint.arb, digits: int):
    """(mpf, err) of x correctly rounded to ``digits`` significant digits, or None if the ball
    straddles a rounding boundary (then more precision is needed).

    The mpf is the decimal at ``digits·log2(10) + 10`` bits; ``err`` bounds |x − mpf| for every
    x in the ball (it includes that binary rounding)."""
    lo, hi = _arb_fraction_bounds(x)
    if lo <= 0:
        return None
    nl, el = _round_sig(lo, digits)
    nh, eh = _round_sig(hi, digits)
    if (nl, el) != (nh, eh):
        return None
    bits = int(math.ceil(digits * _LOG2_10)) + 10
    with mpmath.workprec(bits):
        val = mpmath.mpf(f"{nl}e{el}")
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
    """
    params = _check_params(params)
    X = _F_rows(params)
    e0 = flint.fmpq_poly([c.coeffs()[0] if not c.is_zero() else 0 for c in X])  # F(p̄, 0) = det S
    if e0.degree() <= 0:
        return True
    old = flint.ctx.prec
    flint.ctx.prec = 64
    try:
        while True:
            try:
                sqf = e0 / e0.gcd(e0.derivative())
                return not _positive_real_roots(sqf)
            except _Undecided:  # pragma: no cover - 0 is never a root (det S(0) = 4κpκb)
                flint.ctx.prec *= 2
    finally:
        flint.ctx.prec = old


def _require_static_stability(params: TrackParams) -> None:
    require_static_stability(params)  # one guard and one message for every public function


def _check_structure(res: list, params: TrackParams, method: str) -> None:
    """Count 1/3/5, alternation in α, and the per-branch min/max pattern (module docstring)."""
    details = {"params": str(params), "method": method,
               "pairs": [{"alpha": mpmath.nstr(r.alpha, 20), "p": mpmath.nstr(r.p, 20),
                          "kind": r.kind, "branch": r.branch} for r in res]}
    n = len(res)
    if n not in (1, 3, 5):
        raise ResonanceCountError(
            f"found {n} resonant pairs (expected 1, 3 or 5) for {params}; details: {details['pairs']}",
            details)
    kinds = [r.kind for r in res]
    expect = ["CV" if i % 2 == 0 else "FCV" for i in range(n)]
    if kinds != expect:
        raise ResonanceCountError(
            f"the kinds {kinds} do not alternate CV, FCV, CV, … in α for {params}; "
            f"details: {details['pairs']}", details)
    for k in (1, 2, 3):
        on = sorted((r for r in res if r.branch == k), key=lambda r: r.p)
        ks = [r.kind for r in on]
        if ks != ["CV" if i % 2 == 0 else "FCV" for i in range(len(ks))] or \
                (len(ks) % 2 == 1) != (k == 3):
            raise ResonanceCountError(
                f"branch {k} carries stationary points {ks} in increasing p, which contradicts its "
                f"end behaviour (module docstring) for {params}; details: {details['pairs']}", details)


def critical_velocities(params: TrackParams, digits: int = 30, *, max_prec: int | None = None,
                        _force_field_gcd: bool = False) -> ResonanceTable:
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
    max_prec : int, optional
        Cap on the working precision in bits (default ``64 × digits + 4096``).

    Returns
    -------
    ResonanceTable
        1, 3 or 5 :class:`Resonance` pairs sorted by α, alternating CV, FCV, CV, …

    Raises
    ------
    ValueError
        Bad arguments, or ηN above the static buckling limit (no steady state).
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
    """
    params = _check_params(params)
    digits = _check_digits(digits)
    _require_static_stability(params)
    S = _build_system(params, force_field_gcd=_force_field_gcd)
    need = int(math.ceil(digits * _LOG2_10))
    prec = need + 64
    cap = max_prec if max_prec is not None else 64 * digits + 4096
    old = flint.ctx.prec
    try:
        while True:
            flint.ctx.prec = prec
            try:
                res = _attempt(S, digits)
                break
            except _Undecided as why:
                last = str(why)
            if prec >= cap:
                raise RuntimeError(
                    f"critical_velocities: could not certify {digits} digits within {cap} bits "
                    f"({last}) for {params}")
            prec = min(cap, 2 * prec)
    finally:
        flint.ctx.prec = old
    _check_structure(res, params, "exact")
    return ResonanceTable(params, tuple(res), digits, "exact", prec)


def _attempt(S: _System, digits: int):
    P_arb = S.params.as_tuple(lambda f: flint.arb(_fq(f)))
    pts = _points_at_prec(S)
    items = []
    for a0, x0 in pts:
        alpha, p = a0.sqrt(), x0.sqrt()
        ca = _certified_decimal(alpha, digits)
        cp = _certified_decimal(p, digits)
        if ca is None or cp is None:
            raise _Undecided("decimal rounding")
        k, kind = _label(S, P_arb, a0, x0)
        lo, hi = _arb_fraction_bounds(alpha)
        items.append(((lo + hi) / 2, alpha, Resonance(ca[0], cp[0], kind, k, ca[1], cp[1])))
    items.sort(key=lambda t: t[0])
    for (_, a, _), (_, b, _) in zip(items, items[1:]):
        if not a < b:
            raise _Undecided("separating close α")
    return [r for _, _, r in items]


# --------------------------------------------------------------------- modal route
def _modal_float(params: TrackParams, p: np.ndarray):
    """λ_k(p) = ϖ_k(p)² (sorted, shape (n, 3)) and dλ_k/dp from the generated cubic (Eq. 68)."""
    P = params.as_tuple(float)
    p = np.asarray(p, dtype=float)
    e = [np.broadcast_to(np.asarray(c, dtype=float), p.shape) for c in gen.modal_cubic(p, *P)]
    ed = [np.broadcast_to(np.asarray(c, dtype=float), p.shape) for c in gen.modal_cubic_dp(p, *P)]
    C = np.zeros(p.shape + (3, 3))
    C[..., 1, 0] = 1.0
    C[..., 2, 1] = 1.0
    C[..., 0, 2] = -e[0] / e[3]
    C[..., 1, 2] = -e[1] / e[3]
    C[..., 2, 2] = -e[2] / e[3]
    lam = np.sort(np.linalg.eigvals(C).real, axis=-1)
    Ep = ed[0][..., None] + ed[1][..., None] * lam + ed[2][..., None] * lam ** 2
    El = e[1][..., None] + 2 * e[2][..., None] * lam + 3 * e[3][..., None] * lam ** 2
    dlam = -Ep / El
    return lam, dlam


def dispersion_branches(params: TrackParams, p) -> np.ndarray:
    """ϖ_k(p) for k = 1, 2, 3 (columns, ascending), from det(S(p) − ϖ²M) = 0 (Eqs. 67–68).

    Float evaluation for plotting and scans; NaN where ϖ_k² < 0 (beyond the buckling limit).
    """
    params = _check_params(params)
    lam, _ = _modal_float(params, np.asarray(p, dtype=float))
    with np.errstate(invalid="ignore"):
        return np.where(lam >= 0, np.sqrt(np.abs(lam)), np.nan)


def alpha_branches(params: TrackParams, p) -> np.ndarray:
    """α_k(p) = ϖ_k(p)/p (Sec. 3.4): the velocity ratio at which the force excites ϖ_k at p."""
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
            E = ((e[3] * lam + e[2]) * lam + e[1]) * lam + e[0]
            El = (3 * e[3] * lam + 2 * e[2]) * lam + e[1]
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
        ed = gen.modal_cubic_dp(p, *self.P())
        Ep = (ed[2] * lam + ed[1]) * lam + ed[0]
        El = (3 * e[3] * lam + 2 * e[2]) * lam + e[1]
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
    """
    params = _check_params(params)
    digits = _check_digits(digits)
    _require_static_stability(params)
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
    _check_structure(uniq, params, "modal")
    return ResonanceTable(params, tuple(uniq), digits, "modal", int(math.ceil((digits + 15) * _LOG2_10)))


def resonance_agreement(a: ResonanceTable, b: ResonanceTable) -> dict:
    """Compare two resonance tables (e.g. the exact and the modal route).

    Returns a dict: ``count_agree``, ``labels_agree`` (same count, kinds and branches in the
    same order) and ``digits``: the smallest number of agreeing significant digits over all α
    and p, −log10 of the largest relative difference (``math.inf`` if identical; ``0`` if the
    counts differ).
    """
    count = len(a) == len(b)
    labels = count and all(x.kind == y.kind and x.branch == y.branch for x, y in zip(a, b))
    if not count:
        return {"count_agree": False, "labels_agree": False, "digits": 0}
    worst = mpmath.mpf(0)
    with mpmath.workdps(max(a.digits, b.digits) + 10):
        for x, y in zip(a, b):
            for u, v in ((x.alpha, y.alpha), (x.p, y.p)):
                worst = max(worst, abs(u - v) / abs(u))
        d = math.inf if worst == 0 else float(-mpmath.log10(worst))
    return {"count_agree": True, "labels_agree": bool(labels), "digits": d}
