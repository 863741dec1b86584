"""Crossings of a level ηM by the traced branches: bracketed on the samples, solved on the slices
or along the chord, certified by a Krawczyk test (level_crossing)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
import math

from .level_crossing import level_newton_float

from .continuation import Tracer
from .problem import RIGID
from .settings import S_ALPHA


@dataclass(frozen=True)
class LevelEvent:
    """A crossing of the level ηM by a traced branch: (α, q) as floats (certified on demand)."""

    alpha: float
    q: float


def level_events(params, e: float, lo, hi, lines, solved=None) -> list:
    """The crossings of the level ηM (= the window top of ``lines``) by the traced branches:
    at every clipped end "eta_M_max" the crossing is bracketed by two traced samples (inside and
    outside the window) and solved (:func:`solve_level_crossing`); duplicates merged.  The level
    is that of the lines' contact (``lines.kappa_c``).  Returns (events, failed): the α of the
    ends whose crossing could not be solved.  ``solved``, a dict, receives the solution (α, q)
    of each end, by (branch index, 0 or −1) (see :func:`through_solved_crossings`).

    Examples
    --------
    The crossings of ηM = 15 by the lines of Case 4 at damping 0.01 (the events that
    :func:`~trackstab_exact.instability.unstable_intervals` certifies):

    >>> from trackstab_exact import instability_lines
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> L = instability_lines(P, ("0.5", "0.6"), 15, digits=10)
    >>> events, failed = level_events(P, 15.0, "0.5", "0.6", L)
    >>> [(round(e.alpha, 8), round(e.q, 8)) for e in events], failed
    ([(0.56677528, 0.10993804)], [])
    """
    problem = lines.problem
    found, failed = [], []
    for bi, b in enumerate(lines.branches):
        failed += [float(b.alpha[idx]) for idx in open_asymptotic_ends(b, e)]
        for k, (end, idx) in enumerate(((b.ends[0], 0), (b.ends[1], -1))):
            if end != "eta_M_max":
                continue
            start = (float(b.alpha[idx]), float(b.q[idx]))
            if b.end_brackets[k] is not None:
                r = solve_level_crossing(params, e, *b.end_brackets[k], problem=problem)
            else:
                r = level_newton_float(params, e, *start, problem=problem)
            if r is None:
                failed.append(start[0])  # a crossing that could not be solved: never dropped
                continue
            if solved is not None:
                solved[(bi, idx)] = r
            if float(lo) < r[0] < float(hi):
                found.append(LevelEvent(*r))
    return dedupe_events(found), failed


def through_solved_crossings(lines, solved, e: float):
    """``lines`` with the end point of each branch that leaves the window through its top moved
    from the interpolated level point to the solved crossing (α, q) at ηM = e (``solved`` of
    :func:`level_events`): the branch formula then changes N where the crossings are, not where
    a coarse pair of samples puts the level (a shallow dip below the level between sparse
    samples)."""
    if not solved:
        return lines
    branches = list(lines.branches)
    for (bi, idx), (a, q) in solved.items():
        b = branches[bi]
        alpha, qs, eta = b.alpha.copy(), b.q.copy(), b.eta_M.copy()
        alpha[idx], qs[idx], eta[idx] = a, q, e
        branches[bi] = dataclasses.replace(b, alpha=alpha, q=qs, eta_M=eta)
    return dataclasses.replace(lines, branches=tuple(branches))


def open_asymptotic_ends(b, e: float) -> list:
    """Indices (0, -1) of the ends of branch ``b`` that go to ηM → ∞ (q → 0 or Re K → 0) from a
    last sample below the level e: a crossing of e lies beyond the samples there.  (The tracer
    approaches both asymptotes until ηM exceeds the window's cap, so this is empty unless a
    trace gave up at its smallest step.)

    Examples
    --------
    >>> from trackstab_exact import instability_lines
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> L = instability_lines(P, ("0.5", "0.6"), 20, digits=10)
    >>> open_asymptotic_ends(L.branches[0], 15.0)
    []
    """
    return [idx for end, idx in ((b.ends[0], 0), (b.ends[1], -1))
            if end in ("q->0", "K->0") and 0 < b.eta_M[idx] < e]


def solve_level_crossing(params, e: float, inside, outside, problem=RIGID):
    """The crossing of the level ηM = e by a branch between two traced samples (α, q), inside
    (ηM < e) and outside: Newton on π − 2e q² E = 0 (:func:`level_newton_float`, E the
    effective flexibility of ``problem``, K + c for a rigid mass on a contact c) from the point
    of the branch found along the chord (:func:`_level_on_chord`), else by bisection on slices
    (:func:`_level_on_slices`), else from the chord's last iterate or the inside sample (seeds
    only: what counts is Newton's converged solution).  A Newton result is kept only next to
    the bracket — q within the samples' q-range widened by their q-distance, α within their
    α-range widened by the same relative amount (the arc can bulge beyond both samples in α at a
    fold between them) — as a step to another crossing is not this one; or next to a start that
    is a point of the branch between the samples (the chord's or the slices' converged point:
    the arc may bulge beyond both samples in q too), within 10⁻⁸ of it relatively; or next to
    the step between the samples in the tracer's coordinates (:func:`_on_the_step`).  None when
    no start converges there."""
    (a0, q0), (a1, q1) = inside, outside
    # the arc between the samples may bulge beyond both in α (a fold between them): as far in α,
    # relatively, as the samples are apart in q
    dq = abs(q1 - q0)
    reach = abs(a1 - a0) + dq * max(a0, a1) / min(q0, q1) + 1e-12 * abs(a0)
    chord = _level_on_chord(params, e, inside, outside, problem=problem)
    converged = chord if chord is not None and chord[2] else None
    seed = chord if chord is not None and not chord[2] else None
    starts = ((lambda: converged, True),
              (lambda: _level_on_slices(params, e, inside, outside, problem=problem), True),
              (lambda: seed, False), (lambda: inside, False))
    for find, on_branch in starts:
        start = find()
        if start is None:
            continue
        start = start[:2]
        r = level_newton_float(params, e, *start, problem=problem)
        if r is None:
            continue
        if (min(a0, a1) - reach <= r[0] <= max(a0, a1) + reach
                and min(q0, q1) - dq <= r[1] <= max(q0, q1) + dq):
            return r
        if on_branch and _next_to(r, start, 1e-8):
            return r
        if _on_the_step(params, r, inside, outside, problem):
            return r
    return None


def _on_the_step(params, r, inside, outside, problem=RIGID, frac=0.25) -> bool:
    """Whether the point ``r`` = (α, q) lies next to the step between the two samples in the
    tracer's coordinates (λA, v) around their nearest branch point — within ``frac`` of the chord's
    length from the chord — where the traced arc is near its chord (a step turns by under 14°):
    next to a singular frequency the arc of one step can pass a fold whose α lies beyond both
    samples by far more than they are apart in q relative to q (their q-scale there is the
    branch point's |Im q_b|)."""
    (a0, q0), (a1, q1) = inside, outside
    tr = Tracer(params, min(a0, a1, r[0]), max(a0, a1, r[0]), math.inf, problem=problem)
    bid = tr.nearest(a0, q0)[0]
    pts = []
    for a, q in (inside, outside, r):
        ref = _reference_at(tr, bid, a)
        if ref is None:
            return False
        pts.append((a / S_ALPHA, tr.coords(q, ref), ref))
    e = tr.ev(pts[0][0], pts[0][1], pts[0][2])
    if e is None:
        return False
    lam = tr.metric_scale(e)
    (x0, y0), (x1, y1), (x, y) = ((lam * A, v) for A, v, _ref in pts)
    dx, dy = x1 - x0, y1 - y0
    chord = math.hypot(dx, dy)
    if not chord > 0:
        return False
    t = min(1.0, max(0.0, ((x - x0) * dx + (y - y0) * dy) / chord ** 2))
    return math.hypot(x - x0 - t * dx, y - y0 - t * dy) <= frac * chord


def _reference_at(tr, bid, a):
    """The tracer's reference (id, q_b, dq_b/dα, α, 0) of branch point ``bid`` at α = ``a`` (no
    curvature term: the coordinates of one α), or None where it is not tracked there."""
    got = tr.ref_point(a, bid)
    return None if got is None else (bid, got[0], got[1], a, 0j)


def _next_to(r, start, rtol) -> bool:
    """Whether the point ``r`` = (α, q) lies within ``rtol`` of ``start``, relatively, in both."""
    return all(abs(x - x0) <= rtol * abs(x0) for x, x0 in zip(r, start))


def dedupe_events(found):
    found = sorted(found, key=lambda ev: ev.alpha)
    out = []
    for ev in found:
        if any(abs(ev.alpha - o.alpha) <= 1e-13 * ev.alpha and abs(ev.q - o.q) <= 1e-9 * ev.q
               for o in out[-3:]):
            continue
        out.append(ev)
    return out


def _level_on_slices(params, e: float, inside, outside, iters=60, problem=RIGID):
    """As :func:`_level_on_chord`, where the branch bends too much between the two samples for
    its chord: ηM − e is bracketed in α between them, each α solved for q at fixed α in the
    coordinates the tracer uses (v = asinh((q − Re q_b)/|Im q_b|) around the nearest branch
    point), from q interpolated geometrically.  None where that fails too (e.g. a fold between
    the samples)."""
    (a0, q0), (a1, q1) = inside, outside
    tr = Tracer(params, min(a0, a1), max(a0, a1), math.inf, problem=problem)
    bid = tr.nearest(a0, q0)[0]
    r0, r1 = _reference_at(tr, bid, a0), _reference_at(tr, bid, a1)
    if r0 is None or r1 is None:
        return None
    v0, v1 = tr.coords(q0, r0), tr.coords(q1, r1)

    def eta_at(t):
        a = a0 + t * (a1 - a0)
        ref = _reference_at(tr, bid, a)
        if ref is None:
            return None
        ev = tr.correct_fixed_alpha(a / S_ALPHA, v0 + t * (v1 - v0), ref, rtol=1e-10)
        s = None if ev is None else tr.sample(ev)
        if s is None or not math.isfinite(s.eta_M):
            return None
        return ev.af, ev.q, s.eta_M - e

    lo_, hi_ = (0.0, eta_at(0.0)), (1.0, eta_at(1.0))
    if lo_[1] is None or hi_[1] is None or not (lo_[1][2] < 0 < hi_[1][2]):
        return None
    for _ in range(iters):
        t = 0.5 * (lo_[0] + hi_[0])
        r = eta_at(t)
        if r is None:
            return None
        if r[2] < 0:
            lo_ = (t, r)
        else:
            hi_ = (t, r)
        if hi_[0] - lo_[0] <= 1e-12:
            break
    return lo_[1][0], lo_[1][1]


def _level_on_chord(params, e: float, inside, outside, iters=40, problem=RIGID):
    """The point of the branch where ηM = e between two traced samples (α, q) inside (ηM < e)
    and outside the window: points t of the chord are moved onto Im K = 0 along its normal (in
    coordinates scaled by the chord), and ηM − e is bracketed in t (Illinois regula falsi).
    Returns (α, q, converged) — the last iterate when the bracketing did not converge (a seed,
    never an answer) — or None where a point of the chord cannot be moved onto the curve."""
    (a0, q0), (a1, q1) = inside, outside
    da, dq = a1 - a0, q1 - q0
    da = da if da != 0 else 1e-16 * a0
    dq = dq if dq != 0 else 1e-16 * q0
    seeds = [None]

    def on_curve(t):
        s = 0.0
        for _ in range(30):
            a, q = a0 + (t + s) * da, q0 + (t - s) * dq
            if not (a > 0 and q > 0):
                return None
            v = problem.scan_problem.point(params, a, q, rtol=1e-8, seeds=seeds[0])
            seeds[0] = v.poles
            gs = v.Ka.imag * da - v.Kq.imag * dq  # d Im K / ds
            if gs == 0 or not math.isfinite(gs):
                return None
            step = -v.K.imag / gs
            s += step
            # converged at the noise level of K or at the resolution of the float coordinates
            if (abs(v.K.imag) <= 4 * v.rel_error * abs(v.K)
                    or (abs(step * da) <= 4 * math.ulp(a) and abs(step * dq) <= 4 * math.ulp(q))):
                return a, q, problem.level_of(q, v.K.real) - e
        return None

    lo_, hi_ = (0.0, on_curve(0.0)), (1.0, on_curve(1.0))
    if lo_[1] is None or hi_[1] is None or not (lo_[1][2] < 0 < hi_[1][2] or hi_[1][2] < 0 < lo_[1][2]):
        return None
    side = 0
    for _ in range(iters):
        (t0, r0), (t1, r1) = lo_, hi_
        f0, f1 = r0[2], r1[2]
        t = t0 - f0 * (t1 - t0) / (f1 - f0)
        r = on_curve(t)
        if r is None:
            return None
        if abs(r[2]) <= 1e-13 * e or abs(t1 - t0) <= 1e-15:
            return r[0], r[1], True
        if (r[2] < 0) == (f0 < 0):
            lo_ = (t, r)
            if side == -1:
                hi_ = (t1, (r1[0], r1[1], r1[2] / 2))
            side = -1
        else:
            hi_ = (t, r)
            if side == 1:
                lo_ = (t0, (r0[0], r0[1], r0[2] / 2))
            side = 1
    return r[0], r[1], False  # not converged: never an answer, a seed for Newton at most
