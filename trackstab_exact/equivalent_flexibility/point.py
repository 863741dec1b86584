"""The single-point path flexibility_point: K, ∂K/∂q, ∂K/∂α at one (α, q) from stacked dense
tables, with the float tiers' error bounds and the ball fallback."""

from __future__ import annotations

from fractions import Fraction
import dataclasses
import math

import numpy as np

from trackstab_exact.core.numbers import GaussianRational

from trackstab_exact.core.checks import check_rtol
from trackstab_exact.guards import check_params
from trackstab_exact.core.precision import cap_for, digits_for_rtol
from .args import binary_float, exact_complex
from . import point_kernel
from . import point_kernel_dd
from .ball import flexibility_balls
from .float_batch import float_sums, group_eval, residue_terms_float
from .float_discs import valid_seeds
from .float_roots import companion_roots, powers, root_error, separation
from .model import EPS, EPS_LD, HAVE_LD, model_for
from .stack import point_stack, point_stack_dd
from .tiers import BALL, DOUBLE_DOUBLE, FLOAT64, LONGDOUBLE, Rung, climb
from .values import FLEXIBILITY_STATS, FlexibilityPoint


def _point_terms(model, af: float, q: complex, seeds=None, dtype=complex):
    """The float residue terms (as :func:`_float_terms`) of K, ∂K/∂q, ∂K/∂α at ONE point, in
    float64 or (``dtype=np.clongdouble``, seeded) longdouble, with a handful of array
    operations: power tables and matrix products instead of Horner rows, the same root polish
    (one Newton step, up to three more while the residual exceeds 20nε·scale), the same error
    bounds (:func:`root_error`, :func:`residue_terms_float`).  None if the leading
    coefficient vanishes in floating point."""
    st = point_stack(model, dtype)
    n = st.n
    eps = EPS if np.dtype(dtype) == np.dtype(complex) else EPS_LD
    Vq = powers(np.array([q], dtype=dtype), st.T.shape[1] - 1)[0]
    Va = powers(np.array([af], dtype=dtype), st.T.shape[2] - 1)[0]
    c = (st.T @ Va) @ Vq
    if c[n] == 0 or not np.all(np.isfinite(c)):
        return None
    Ca3 = np.abs(c[:n + 1]) + 4 * st.nqa3 * eps * ((st.A3 @ np.abs(Va)) @ np.abs(Vq))
    M = (st.D @ c).reshape(11, n + 1).T
    if valid_seeds(seeds, n):
        R = np.array(seeds, dtype=dtype)
    else:
        R = companion_roots(c[None, :n + 1].astype(complex))[0].astype(dtype)
    for it in range(4):
        V = powers(R, n)
        Y = V @ M[:, :2]
        if it > 0:
            scale = np.abs(V) @ Ca3
            if not np.any(np.abs(Y[:, 0]) > 20 * n * eps * scale):
                break
        with np.errstate(all="ignore"):
            dz = Y[:, 0] / Y[:, 1]
        R = R - np.where(np.isfinite(dz), dz, 0)
    V = powers(R, n)
    Y = V @ M
    aV = np.abs(V)
    scale = aV @ Ca3
    nscale = aV[:, :st.m + 1] @ np.abs(M[:st.m + 1, 3])
    err = root_error(Y[:, 0], Y[:, 1], scale, n, eps)
    sep = separation(R[None])[0]
    T = residue_terms_float(R, err, sep, Y[:, 1], Y[:, 2], Y[:, 3], Y[:, 4], scale, nscale,
                             [(Y[:, 5], Y[:, 6], Y[:, 7]), (Y[:, 8], Y[:, 9], Y[:, 10])], 0.0, n, eps)
    with np.errstate(all="ignore"):
        margin = np.abs(R.imag) / err
    T = {k: (v[None] if isinstance(v, np.ndarray) else ([x[None] for x in v] if isinstance(v, list) else v))
         for k, v in T.items()}
    T.update(up=(R.imag > 0)[None], amb=(~(margin >= 4))[None])
    return T



def flexibility_point(params, alpha, q, xi=0, *, rtol=1e-10, seeds=None, min_tier=1,
                      maxprec=None) -> FlexibilityPoint:
    """K(ξ, q), ∂K/∂q, ∂K/∂α at ONE point (α, q), cheaply, with a real error bound (Eq. 37).

    The single-point path of :func:`flexibility` for continuations that need thousands of
    sequential values at ever new α: the coefficients come from the dense (q, α) tables (no
    per-α exact work), the float machinery is the same as the vectorized float mode's (same
    root error bounds, margins and residue error estimate; small batches are evaluated through
    power tables), and so are the fallback tiers: float64 → double-double (compiled, at ξ = 0;
    longdouble otherwise) → ball arithmetic at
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
    check_params(params)
    rtol = check_rtol(rtol)
    if min_tier not in (1, 2, 3):
        raise ValueError(f"min_tier must be 1, 2 or 3, got {min_tier!r}")
    af = binary_float(alpha, "alpha", nonnegative=True)
    xif = binary_float(xi, "xi")
    qc = complex(q) if isinstance(q, (int, float, complex, np.number)) else complex(exact_complex(q, "q"))
    if not (math.isfinite(af) and math.isfinite(qc.real) and math.isfinite(qc.imag)):
        raise ValueError("alpha and q must be finite")
    pending = _Pending(_Point(model_for(params), af, qc, xif, rtol), seeds, min_tier == 1, maxprec)
    return climb(_FROM_TIER_1 if min_tier <= 2 else _FROM_TIER_3, pending, _Pending.size).point


@dataclasses.dataclass(slots=True)
class _Pending:
    """One point on its way up the ladder: its inputs, whether tier 1 may answer (``min_tier``
    1), the precision cap of the ball tier, the answer once a tier gave one, and the last valid
    float64 poles (None before tier 1 or when it found none)."""

    pt: "_Point"
    seeds: object
    accept_float64: bool
    maxprec: object
    point: FlexibilityPoint | None = None
    roots: np.ndarray | None = None

    def size(self) -> int:
        """1 while the point waits for a tier, 0 once answered."""
        return int(self.point is None)

    def has_roots(self) -> bool:
        """Whether tier 1 left a valid pole set (the seeds of tier 2)."""
        return self.roots is not None and bool(np.isfinite(self.roots).all())


def _float64_rung(s: _Pending) -> _Pending:
    """Tier 1: its point if accepted, else its poles."""
    first = _float64_tier(s.pt, s.seeds, s.accept_float64)
    s.point, s.roots = first.point, first.roots
    return s


def _double_double_applies(s: _Pending) -> bool:
    """Double-double is tier 2 at ξ = 0 with the compiled kernels (compiled here, at its first use)."""
    return (s.has_roots() and s.pt.xi == 0 and point_kernel.AVAILABLE
            and point_kernel_dd.compile_kernel())


def _longdouble_applies(s: _Pending) -> bool:
    """Longdouble is tier 2 elsewhere, where it is wider than float64."""
    return HAVE_LD and s.has_roots() and not _double_double_applies(s)


def _double_double_rung(s: _Pending) -> _Pending:
    """Tier 2 in double-double from the float64 poles."""
    s.point = _double_double_tier(s.pt, s.roots)
    return s


def _longdouble_rung(s: _Pending) -> _Pending:
    """Tier 2 in numpy longdouble from the float64 poles."""
    s.point = _longdouble_tier(s.pt, s.roots)
    return s


def _ball_rung(s: _Pending) -> _Pending:
    """Tier 3: ball arithmetic; answers or raises."""
    s.point = _ball_tier(s.pt, s.roots, s.maxprec)
    return s


#: the ladder of :mod:`.tiers` for one point: float64 (its poles seed the next tiers), the
#: level-2 tier that applies, balls; ``min_tier`` 3 starts at the balls
_FROM_TIER_1 = (Rung(FLOAT64, _float64_rung), Rung(DOUBLE_DOUBLE, _double_double_rung, _double_double_applies),
                Rung(LONGDOUBLE, _longdouble_rung, _longdouble_applies), Rung(BALL, _ball_rung))
_FROM_TIER_3 = (Rung(BALL, _ball_rung),)


@dataclasses.dataclass(frozen=True)
class _Point:
    """The checked inputs of :func:`flexibility_point`: model, α and q as floats, ξ, rtol."""

    model: object
    af: float
    q: complex
    xi: float
    rtol: float

    @property
    def close_up(self) -> bool:
        """Whether the contour closes in the upper half p-plane (ξ ≥ 0)."""
        return self.xi >= 0

    def result(self, S, rel, ex, tier, R) -> FlexibilityPoint:
        """A float tier's sums (length-1 arrays) as the FlexibilityPoint it returns."""
        return self.point(S[0], ex[0][0], ex[1][0], rel[0], tier, R[0])

    def point(self, S, Gq, Ga, rel, tier, poles) -> FlexibilityPoint:
        """The residue sums of K, ∂K/∂q, ∂K/∂α (K = ±2πi S) as a FlexibilityPoint."""
        sgn = (2j * np.pi) if self.close_up else (-2j * np.pi)
        return FlexibilityPoint(complex(sgn * S), complex(sgn * Gq), complex(sgn * Ga), float(rel),
                                tier, poles)

    def group(self, R0, dtype=complex):
        """:func:`group_eval` at this point alone (the path for ξ ≠ 0), with all derivatives."""
        return group_eval(self.model, np.zeros(1, dtype=int), None, np.array([self.q]),
                          np.array([self.af]), self.xi, self.close_up, True, True, False,
                          dtype=dtype, R0=R0, rtol=self.rtol)


@dataclasses.dataclass(frozen=True)
class _Float64Outcome:
    """What tier 1 gives: the accepted point (or None) and its last valid root set (or None)."""

    point: FlexibilityPoint | None
    roots: np.ndarray | None


def _float64_tier(pt: _Point, seeds, accept: bool) -> _Float64Outcome:
    """Tier 1 (float64): Newton from ``seeds`` if given, else (or if they fail) companion eigenvalues."""
    R = None
    tries = (None,) if seeds is None else (np.asarray(seeds, dtype=complex), None)
    for seed in tries:
        if pt.xi == 0 and point_kernel.AVAILABLE:
            out = _compiled_terms(pt, seed)
            if out is None:
                break
            S, Gq, Ga, rel, R = out
            if accept and rel <= pt.rtol:
                return _Float64Outcome(pt.point(S, Gq, Ga, rel, 1, R), R[None, :])
            R = R[None, :]
            rel = np.array([rel])
        else:
            if pt.xi == 0:
                T = _point_terms(pt.model, pt.af, pt.q, seed)
                if T is None:
                    break
                S, rel, _m, _c, ex = float_sums(T, pt.close_up)
                R = T["p"]
            else:
                S, rel, _m, _c, ex, R = pt.group(None if seed is None else seed[None, :])
            if accept and rel[0] <= pt.rtol:
                return _Float64Outcome(pt.result(S, rel, ex, 1, R), R)
        if not np.isfinite(R).all():
            R = None
        elif np.isfinite(rel[0]):
            break  # a valid root set whose bound is just too weak: eigenvalues would not help
    return _Float64Outcome(None, R)


def _compiled_terms(pt: _Point, seed):
    """Tier 1 at ξ = 0 through the compiled kernel (:mod:`.point_kernel`): the residue sums
    (S, G_q, G_α; K = ±2πi S), their relative error and the poles (n,), or None."""
    st = point_stack(pt.model)
    if not valid_seeds(seed, st.n):
        seed = None
    return point_kernel.point_float64(st, pt.af, pt.q, seed, EPS, pt.close_up,
                                      lambda c: companion_roots(c[None, :])[0])


def _double_double_tier(pt: _Point, R) -> FlexibilityPoint | None:
    """Tier 2 (double-double, :mod:`.point_kernel_dd`) from the float64 roots ``R``."""
    FLEXIBILITY_STATS.double_double_points += 1
    r = point_kernel_dd.point_dd(point_stack_dd(pt.model), pt.af, pt.q, R[0], pt.close_up)
    if r is None or not r[3] <= pt.rtol:
        return None
    S, Gq, Ga, rel, R2 = r
    return pt.point(S, Gq, Ga, rel, 2, R2)


def _longdouble_tier(pt: _Point, R) -> FlexibilityPoint | None:
    """Tier 2 (numpy longdouble) after the float64 roots ``R``; None if its estimate exceeds rtol."""
    FLEXIBILITY_STATS.longdouble_points += 1
    if pt.xi == 0:
        # seeded by the float64 roots (R is (1, n): its row, the shape the seed check accepts, so
        # tier 2 does not recompute the companion eigenvalues)
        T = _point_terms(pt.model, pt.af, pt.q, R[0], dtype=np.clongdouble)
        if T is None:
            return None
        S, rel, _m, _c, ex = float_sums(T, pt.close_up)
    else:
        S, rel, _m, _c, ex, _R2 = pt.group(R, dtype=np.clongdouble)
    if rel[0] <= pt.rtol:
        return pt.result(S, rel, ex, 2, R)
    return None


def _ball_tier(pt: _Point, R, maxprec) -> FlexibilityPoint:
    """Tier 3 (ball arithmetic) at ``digits_for_rtol(rtol)`` digits; poles from the float tiers."""
    digits = digits_for_rtol(pt.rtol)
    qg = GaussianRational(Fraction(pt.q.real), Fraction(pt.q.imag))
    K, Kq, Ka = flexibility_balls(pt.model, Fraction(pt.af), qg, Fraction(pt.xi), digits, "both",
                                  False, cap_for(maxprec, digits))
    poles = R[0] if R is not None else None
    return FlexibilityPoint(complex(K.mid()), complex(Kq.mid()), complex(Ka.mid()),
                            10.0 ** -digits, 3, poles)
