"""The complete slice scan at one α: every real q > 0 with Im Q(α, q) = 0, Q = K for a rigid mass
(grid from the branch points and the vehicle's poles, Hermite error bounds, certified signs, tail
check, Newton refinement of the roots)."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
import math

import numpy as np


from trackstab_exact.equivalent_flexibility.float_batch import COMPILED_ROWS_MAX

from .branch_points import branch_points_cached, q_max, bp_distance
from .problem import RIGID
from .settings import GRID_FACTOR, HERMITE_EPS, IM_SCALE_FACTOR, ROOT_RTOL, ROOT_RTOL_FINAL, SCAN_RTOL


def _scan_grid(bps, q_hi, c=GRID_FACTOR, h_cap=None):
    """Points 0 = q_0 < q_1 < … ≥ q_hi with spacing ≈ c ρ(q) (ρ: distance to the nearest
    branch point), capped at h_cap (default q_hi/40).

    Vectorized: the cell count C(q) = ∫_0^q dq'/(c min(ρ, h_cap/c)) is integrated on the union
    of local geometric grids around every branch point (q_b ± |Im q_b| sinh(c n/2)), which
    resolves ρ, and the grid is placed at the integers of C.
    """
    h_cap = q_hi / 40 if h_cap is None else h_cap
    b = np.asarray(bps, dtype=complex)
    parts = [np.linspace(0.0, q_hi, int(math.ceil(q_hi / h_cap)) * 2 + 1)]
    for z in b:
        x = z.real
        w = max(abs(z.imag), 1e-13 * max(abs(x), 1e-3))
        if x + q_hi < 0 or x - q_hi > q_hi:
            continue
        nmax = math.asinh(2 * q_hi / w) / (0.5 * c)
        n = np.arange(0, int(math.ceil(nmax)) + 1) * (0.5 * c)
        off = w * np.sinh(n)
        off = off[off <= 2 * q_hi]
        parts.append(x + off)
        parts.append(x - off)
    U = np.concatenate(parts)
    U = np.unique(U[(U >= 0) & (U <= q_hi)])
    if U[0] > 0:
        U = np.concatenate([[0.0], U])
    if U[-1] < q_hi:
        U = np.concatenate([U, [q_hi]])
    rho = bp_distance(U, b) if b.size else np.full(U.shape, np.inf)
    rho = np.maximum(rho, 1e-13 * np.maximum(U, 1e-3))  # (a branch point left on the axis)
    dens = 1.0 / (c * np.minimum(rho, h_cap / c))
    C = np.concatenate([[0.0], np.cumsum(0.5 * (dens[1:] + dens[:-1]) * np.diff(U))])
    if not C[-1] < 2e6:  # pragma: no cover - never seen
        raise RuntimeError(f"the q-grid would need {C[-1]:.3g} points (branch points {b})")
    n = int(math.ceil(C[-1]))
    targets = np.arange(0, n + 1, dtype=float)
    q = np.interp(targets, C, U)
    q = np.unique(np.concatenate([q, [q_hi]]))
    return q


@dataclass
class _Samples:
    """g = Im K/q on a q-grid with its derivative, the K values and their error estimates."""

    q: np.ndarray
    K: np.ndarray
    Kq: np.ndarray
    rel: np.ndarray
    g: np.ndarray = None
    gp: np.ndarray = None

    def __post_init__(self):
        q, K, Kq = self.q, self.K, self.Kq
        with np.errstate(all="ignore"):
            g = np.where(q > 0, K.imag / np.where(q > 0, q, 1), Kq.imag)
            gp = np.where(q > 0, (q * Kq.imag - K.imag) / np.where(q > 0, q, 1) ** 2, np.nan)
        self.g, self.gp = g, gp


def evaluate_samples(params, alpha_f, q, rtol=SCAN_RTOL, problem=RIGID):
    """Q (K for a rigid mass) and ∂Q/∂q at the float points q, with their relative error bounds
    (:class:`~trackstab_exact.instability.problem.TracedProblem`).

    Examples
    --------
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> s = evaluate_samples(P, 0.5, [0.5, 1.0])
    >>> [complex(round(k.real, 6), round(k.imag, 6)) for k in s.K], bool(np.all(s.rel <= SCAN_RTOL))
    ([(-0.649397-2.263367j), (-0.434173-0.678675j)], True)
    """
    q = np.asarray(q, dtype=float)
    (K, Kq), rel = problem.values(params, alpha_f, q, derivative=True, rtol=rtol, return_info=True)
    K = np.atleast_1d(np.asarray(K, dtype=complex))
    Kq = np.atleast_1d(np.asarray(Kq, dtype=complex))
    rel = np.atleast_1d(np.asarray(rel, dtype=float))
    rel = np.minimum(rel, rtol)  # the float tiers' estimate, or 10^-digits of the ball fallback
    return _Samples(np.atleast_1d(q), K, Kq, rel)


def sign_certain(params, alpha: Fraction, q: float, what="K", problem=RIGID) -> int:
    """Sign of Im Q(α, q) (what="K") or of Im ∂Q/∂q (what="Kq", used at q = 0) in ball
    arithmetic (Q = K for a rigid mass).

    Examples
    --------
    >>> from fractions import Fraction
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> sign_certain(P, Fraction(1, 2), 0.05), sign_certain(P, Fraction(1, 2), 0.07)
    (1, -1)
    """
    for digits in (12, 25, 50, 100):
        K, Kq = problem.ball(params, alpha, Fraction(q), digits=digits, derivative=True)
        x = (K if what == "K" else Kq).imag
        if x > 0:
            return 1
        if x < 0:
            return -1
    return 0


def _certified_signs(params, alpha: Fraction, s: _Samples, problem=RIGID) -> np.ndarray:
    """sign(g) at the samples; signs the float estimate cannot decide come from ball arithmetic."""
    sg = np.sign(s.g).astype(int)
    absK = np.where(s.q > 0, np.abs(s.K), np.abs(s.Kq))
    val = np.where(s.q > 0, s.K.imag, s.Kq.imag)
    unsure = np.abs(val) <= 50 * s.rel * absK + 1e-300
    for i in np.nonzero(unsure)[0]:
        sg[i] = sign_certain(params, alpha, float(s.q[i]), "K" if s.q[i] > 0 else "Kq", problem)
    return sg


def _hermite_min(qa, qb, ga, gb, ma, mb, nt=24):
    """Samples of the cubic Hermite interpolant on each interval: (values (N, nt), t)."""
    t = np.linspace(0, 1, nt + 2)[1:-1]
    h = (qb - qa)[:, None]
    t2, t3 = t * t, t * t * t
    h00 = 2 * t3 - 3 * t2 + 1
    h10 = t3 - 2 * t2 + t
    h01 = -2 * t3 + 3 * t2
    h11 = t3 - t2
    ma = np.where(np.isfinite(ma), ma, (gb - ga) / (qb - qa))
    mb = np.where(np.isfinite(mb), mb, (gb - ga) / (qb - qa))
    H = (ga[:, None] * h00 + h * ma[:, None] * h10 + gb[:, None] * h01 + h * mb[:, None] * h11)
    return H, t


def carry_signs(q_old, values, q_new):
    """Per-sample integers of the points q_old carried over to the refined grid q_new (0 at
    the new points)."""
    out = np.zeros(q_new.size, dtype=values.dtype)
    out[np.searchsorted(q_new, q_old)] = values
    return out


def replace_samples(s: _Samples, t: _Samples) -> _Samples:
    """s with the values at t's points (a subset of s.q) replaced by t's."""
    idx = np.searchsorted(s.q, t.q)
    K, Kq, rel = s.K.copy(), s.Kq.copy(), s.rel.copy()
    K[idx], Kq[idx], rel[idx] = t.K, t.Kq, t.rel
    return _Samples(s.q, K, Kq, rel)


def merge_samples(s: _Samples, t: _Samples) -> _Samples:
    """s and t as one sorted set of samples (at a q in both, s's values)."""
    return merged_with_origin(s, t)[0]


def merged_with_origin(s: _Samples, t: _Samples):
    """(:func:`merge_samples` of s and t, the index into t of each merged sample, −1 for s's)."""
    q = np.concatenate([s.q, t.q])
    order = np.argsort(q, kind="stable")
    q = q[order]
    keep = np.concatenate([[True], np.diff(q) > 0])
    idx = order[keep]

    def cat(a, b):
        return np.concatenate([a, b])[idx]

    return _Samples(q[keep], cat(s.K, t.K), cat(s.Kq, t.Kq), cat(s.rel, t.rel)), idx - s.q.size


@dataclass
class SliceScan:
    """Raw result of a complete slice scan at one α (internal)."""

    alpha: Fraction
    samples: _Samples
    signs: np.ndarray
    bps: np.ndarray
    q_max: float
    brackets: list
    near_misses: list  # (q, g, scale)
    problem: object = RIGID  # what was scanned: Im Q = 0 (Q = K for a rigid mass)


def sample_rho(q, bps):
    """ρ at the samples q: the distance to the nearest branch point (q itself, at least 1, when
    there is none)."""
    rho = bp_distance(q, bps)
    return np.where(np.isfinite(rho), rho, np.maximum(q, 1.0))


def _interval_bounds(s: _Samples, bps, grid_factor, rho=None, at=None):
    """Hermite error bound for g on each interval [q_j, q_{j+1}] (see module docstring), and
    the scale Mg of g there; ``rho``: :func:`sample_rho` of the samples when known; ``at``: the
    intervals wanted (default all; each interval's values depend on its two ends only).

    The bound is the Cauchy estimate of the interpolation error of g = h/q, h the analytic
    function (K(q) − conj K(conj q))/2i that is Im K on the real axis, with the largest |h| on
    the disc estimated at the ends by :data:`IM_SCALE_FACTOR` · (|Im K| + ρ|Im ∂K/∂q|) plus
    the float error of those values — never more than |K| + ρ|∂K/∂q|, the bound of |h| by |K|
    on the disc (where Im K is a fraction η of K, at damping η, the first bound is the smaller
    by about 1/η).  Mg, which the near-miss test compares extrema with, is the scale of K."""
    q = s.q
    rho = sample_rho(q, bps) if rho is None else rho
    j = np.arange(q.size - 1) if at is None else np.asarray(at, dtype=int)
    MK0 = np.abs(s.K[j]) + rho[j] * np.abs(s.Kq[j])
    MK1 = np.abs(s.K[j + 1]) + rho[j + 1] * np.abs(s.Kq[j + 1])
    MI0 = np.abs(s.K[j].imag) + rho[j] * np.abs(s.Kq[j].imag)
    MI1 = np.abs(s.K[j + 1].imag) + rho[j + 1] * np.abs(s.Kq[j + 1].imag)
    noise = 50 * np.maximum(s.rel[j] * MK0, s.rel[j + 1] * MK1)
    MK = np.maximum(MK0, MK1)
    Mh = np.minimum(MK, IM_SCALE_FACTOR * np.maximum(MI0, MI1) + noise)
    h = q[j + 1] - q[j]
    rho_i = np.minimum(rho[j], rho[j + 1])
    qa = q[j]
    denom = np.maximum(qa, h)
    at0 = qa == 0
    Mg = np.where(at0, np.maximum(MK / denom, np.abs(s.Kq[0])), MK / denom)
    Mhg = np.where(at0, Mg, Mh / denom)  # (the interval at q = 0 keeps the scale of K)
    ratio = np.minimum(h / (grid_factor * np.maximum(rho_i, 1e-300)), 4.0)
    return HERMITE_EPS * ratio ** 4 * Mhg, Mg


def scan_slice(params, alpha: Fraction, *, grid_factor=GRID_FACTOR, rtol=SCAN_RTOL, max_rounds=60,
               problem=RIGID):
    """Every real q > 0 with Im Q(α, q) = 0 at one α (Q = K for a rigid mass; the module
    docstring of :mod:`trackstab_exact.instability` says why none is missed).  The grid is
    refined around the track's branch points and the vehicle's poles alike.

    Examples
    --------
    The slice at α = 1/2 of Case 4 at damping 0.01: one zero of Im K on q > 0 (the point of
    :func:`~trackstab_exact.instability.instability_points`):

    >>> from fractions import Fraction
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> s = scan_slice(P, Fraction(1, 2))
    >>> [round(float(q), 6) for q in refine_roots(P, 0.5, s)]
    [0.058666]
    """
    af = float(alpha)
    bps = np.array(branch_points_cached(params, alpha), dtype=complex)
    if not problem.passes_through:
        bps = np.concatenate([bps, problem.poles()])
    q_hi = q_max(bps)
    grid = _scan_grid(bps, q_hi, grid_factor)
    s, tail = _grid_and_tail(params, af, grid, _tail_points(q_hi), rtol, problem)
    s, q_hi = _with_tail(params, af, s, bps, q_hi, grid_factor, rtol, problem, tail)
    sg = _certified_signs(params, alpha, s, problem)
    s, sg, rho = _refine(params, alpha, s, sg, bps, grid_factor, rtol, max_rounds, problem)
    near = _near_misses(s, sg, rho, bps, grid_factor)
    return SliceScan(alpha, s, sg, bps, q_hi, _brackets(s, sg), near, problem)


def _tail_points(q_hi):
    """The tail grid beyond q_max = ``q_hi``: ten points from 1.25 q_max to 30 q_max."""
    return q_hi * np.geomspace(1.25, 30, 10)


def _grid_and_tail(params, af, grid, tail, rtol, problem):
    """The samples at the sorted ``grid`` and at the ``tail`` beyond it, in one call of the
    evaluator (its rows are taken in q order, so the grid's values are those of a call on the
    grid alone) when the rows fit in one compiled call; else the grid alone."""
    if grid.size + tail.size > COMPILED_ROWS_MAX:
        return evaluate_samples(params, af, grid, rtol, problem), None
    both = evaluate_samples(params, af, np.concatenate([grid, tail]), rtol, problem)
    n = grid.size
    return (_Samples(both.q[:n], both.K[:n], both.Kq[:n], both.rel[:n]),
            _Samples(both.q[n:], both.K[n:], both.Kq[n:], both.rel[n:]))


def _with_tail(params, af, s, bps, q_hi, grid_factor, rtol, problem, first=None):
    """The tail beyond q_max: Q must be within a factor 1/2 of the free-beam value (Im Q < 0) on
    a grid out to 30 q_max, else the scan is extended; (samples, q_max).  ``first``: the samples
    of the first tail grid when they are made already."""
    for _ in range(6):
        tail = _tail_points(q_hi)
        st = first if first is not None else evaluate_samples(params, af, tail, rtol, problem)
        first = None
        dev = np.abs(st.K / problem.tail_reference(tail) - 1)
        bad = (dev >= 0.5) | (st.K.imag >= 0)
        if not bad.any():
            return s, q_hi
        q_new = float(tail[np.nonzero(bad)[0][-1]]) * 2
        extra = _scan_grid(bps, q_new, grid_factor, h_cap=q_new / 40)
        extra = extra[extra > q_hi]
        s = merge_samples(s, evaluate_samples(params, af, extra, rtol, problem))
        q_hi = float(s.q[-1])
    raise RuntimeError(f"K(0, q) does not approach the free-beam limit up to q = {q_hi:g} at α = {af}")  # pragma: no cover


def _refine(params, alpha, s, sg, bps, grid_factor, rtol, max_rounds, problem):
    """Bisect the intervals without a sign change whose Hermite interpolant comes within its
    error bound of zero, round by round, until none does; (samples, signs, ρ at the samples).

    An interval's test depends on its two ends only, and a round only adds midpoints of the
    intervals it flags: an interval that passed once passes again as long as it is not split,
    so each round tests the new intervals (and those flagged before) only; the signs of the
    samples kept are kept too (:func:`_certified_signs` is a function of the sample)."""
    af = float(alpha)
    rho = sample_rho(s.q, bps)
    passed = np.zeros(s.q.size - 1, dtype=bool)
    for _ in range(max_rounds):
        same = (sg[:-1] == sg[1:]) & (sg[:-1] != 0)
        idx = np.nonzero(same)[0]
        if idx.size == 0:
            break
        idx = idx[~passed[idx]]
        bound, _Mg = _interval_bounds(s, bps, grid_factor, rho, idx)
        H, _t = _hermite_min(s.q[idx], s.q[idx + 1], s.g[idx], s.g[idx + 1], s.gp[idx], s.gp[idx + 1])
        m = (H * sg[idx][:, None]).min(axis=1)
        width_ok = (s.q[idx + 1] - s.q[idx]) > 1e-13 * np.maximum(s.q[idx + 1], 1e-300)
        sus = (m < bound) & width_ok
        if not sus.any():
            break
        passed[idx[~sus]] = True
        j = idx[sus]
        t = evaluate_samples(params, af, 0.5 * (s.q[j] + s.q[j + 1]), rtol, problem)
        s, sg, rho, passed = _merge_refined(params, alpha, s, sg, rho, passed, t, bps, problem)
    return s, sg, rho


def _merge_refined(params, alpha, s, sg, rho, passed, t, bps, problem):
    """The refinement's state with the new samples t merged in: the signs and ρ of the new
    samples computed, those of the old ones kept, an interval marked passed while not split."""
    m, src = merged_with_origin(s, t)
    new = src >= 0
    old = np.nonzero(~new)[0]  # the positions of s's samples (all kept, in order)
    fresh = _Samples(m.q[new], m.K[new], m.Kq[new], m.rel[new])
    sg2 = np.empty(m.q.size, dtype=sg.dtype)
    sg2[old] = sg
    sg2[new] = _certified_signs(params, alpha, fresh, problem)
    rho2 = np.empty(m.q.size)
    rho2[old] = rho
    rho2[new] = sample_rho(fresh.q, bps)
    passed2 = np.zeros(m.q.size - 1, dtype=bool)
    whole = old[1:] == old[:-1] + 1  # s's interval i is not split
    passed2[old[:-1][whole]] = passed[whole]
    return m, sg2, rho2, passed2


def _near_misses(s, sg, rho, bps, grid_factor):
    """Interior extrema of g that come close to zero (for closed branches): (q, g, scale)."""
    near = []
    same = (sg[:-1] == sg[1:]) & (sg[:-1] != 0)
    idx = np.nonzero(same & (s.gp[:-1] * s.gp[1:] < 0) & (s.gp[:-1] * sg[:-1] < 0))[0]
    if idx.size:
        _bound, Mg = _interval_bounds(s, bps, grid_factor, rho, idx)
        H, t = _hermite_min(s.q[idx], s.q[idx + 1], s.g[idx], s.g[idx + 1], s.gp[idx], s.gp[idx + 1])
        k = np.argmin(H * sg[idx][:, None], axis=1)
        for n, j in enumerate(idx):
            gmin = float(H[n, k[n]])
            if abs(gmin) < 0.3 * Mg[n]:
                qm = float(s.q[j] + t[k[n]] * (s.q[j + 1] - s.q[j]))
                near.append((qm, gmin, float(Mg[n])))
    return near


def _brackets(s, sg):
    """Brackets (j, j + 1) of the sign changes of g, and (j, j) at the exact zeros inside."""
    n = s.q.size
    j = np.arange(n - 1)
    change = sg[:-1] * sg[1:] < 0
    zero = (sg[1:] == 0) & (j + 1 < n - 1)
    at = np.nonzero((s.q[1:] > 0) & (change | zero))[0]
    return [(int(k), int(k) + 1) if change[k] else (int(k) + 1, int(k) + 1) for k in at]


def _hermite_root(lo, hi, ga, gb, ma, mb, steps=30):
    """A zero of the cubic Hermite interpolant of g on [lo, hi] (values ga, gb of opposite sign,
    slopes ma, mb): a start for Newton that is good to the interpolant's accuracy."""
    h = hi - lo
    ma = ma if math.isfinite(ma) else (gb - ga) / h
    mb = mb if math.isfinite(mb) else (gb - ga) / h

    def H(t):
        t2, t3 = t * t, t * t * t
        return (ga * (2 * t3 - 3 * t2 + 1) + h * ma * (t3 - 2 * t2 + t) + gb * (-2 * t3 + 3 * t2)
                + h * mb * (t3 - t2))

    t0, t1, f0 = 0.0, 1.0, ga
    for _ in range(steps):
        tm = 0.5 * (t0 + t1)
        fm = H(tm)
        if (fm > 0) == (f0 > 0):
            t0, f0 = tm, fm
        else:
            t1 = tm
    return lo + 0.5 * (t0 + t1) * h


def refine_roots(params, af, scan: SliceScan, iters=60):
    """Safeguarded Newton on g = Im K/q in every bracket of the scan; returns root q values.

    Single-point values of K (:func:`flexibility_point`): accurate to ROOT_RTOL while the
    iteration moves, to ROOT_RTOL_FINAL once it reaches that noise level (a few last steps).
    An exact zero is kept (it is a bracket end then); an iteration that runs out of steps
    returns the middle of its (always valid) bracket."""
    s, sg = scan.samples, scan.signs
    out = []
    for a, b in scan.brackets:
        lo, hi = float(s.q[a]), float(s.q[b])
        if lo == hi:
            out.append(lo)
            continue
        slo = sg[a]
        x = _hermite_root(lo, hi, float(s.g[a]), float(s.g[b]), float(s.gp[a]), float(s.gp[b]))
        rtol, seeds = ROOT_RTOL, None
        for _ in range(iters):
            v = scan.problem.point(params, af, x, rtol=rtol, seeds=seeds)
            seeds = v.poles
            g = v.K.imag / x
            gp = (x * v.Kq.imag - v.K.imag) / (x * x)
            if abs(v.K.imag) <= 4 * v.rel_error * abs(v.K):  # at the noise level of K
                if rtol == ROOT_RTOL_FINAL:
                    break
                rtol = ROOT_RTOL_FINAL
                continue
            if g == 0:
                break
            if (g > 0) == (slo > 0):
                lo = x
            else:
                hi = x
            xn = x - g / gp if gp != 0 else math.nan
            if not (lo < xn < hi):
                xn = 0.5 * (lo + hi)
            done = abs(xn - x) <= 2e-16 * x or hi - lo <= 4e-16 * x
            x = xn
            if done:
                break
        else:
            x = 0.5 * (lo + hi)
        out.append(x)
    return np.array(out, dtype=float)
