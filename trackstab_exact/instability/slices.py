"""Which α get a complete slice scan: the seeding grid, ladders down to the cores of singular-
frequency crossings, near-miss slices; the slice jobs and where they run."""

from __future__ import annotations

import collections
import concurrent.futures
import contextlib
from dataclasses import dataclass
from fractions import Fraction
import math

import numpy as np


from trackstab_exact.core.jobs import run_jobs, shutdown_pool

from .argument import stability_by_argument
from .branch_points import bp_distance, bp_newton_table, branch_points_full, d3_table, prepare_tables
from .points import points_from_scan
from .problem import RIGID
from .scan import scan_slice
from .settings import GRID_FACTOR, LADDER_RATIO, MAX_CORE_WIDTH, SCAN_RTOL
from trackstab_exact.core.caches import register
from trackstab_exact.errors import OnStabilityBoundary


@dataclass(frozen=True)
class _SliceData:
    """Picklable result of one slice scan (a work item of :func:`instability_lines`)."""

    alpha: Fraction
    q: tuple
    eta_M: tuple
    sign: tuple
    dq_dalpha: tuple
    deta_dalpha: tuple
    rho: tuple
    near: tuple  # (q, g, scale, dg/dα)
    n_samples: int
    bp_q: tuple = ()   # singular branch points near the positive real axis
    bp_dq: tuple = ()  # their dq_b/dα
    bp_p: tuple = ()   # the double root p_b of each
    q_max: float = math.inf  # above it the scan proved K free-beam-like (no crossing)
    counts: tuple = ()  # ((ηM, κc), N) of a rigid mass, N from this scan by the argument principle


def _slice_job(args) -> _SliceData:
    """Complete scan at one α (pure function of picklable inputs: any executor can run it); the
    work item is (params, α, grid_factor), (params, α, grid_factor, problem), or (params, α,
    grid_factor, RIGID, levels) with ``levels`` ((ηM, κc), …) of rigid masses whose N the
    argument principle counts on this scan (:func:`slice_count`)."""
    params, alpha, grid_factor = args[:3]
    problem = args[3] if len(args) > 3 else RIGID
    scan = scan_slice(params, alpha, grid_factor=grid_factor, problem=problem)
    counted = len(args) > 4 and problem == RIGID and float(grid_factor) == GRID_FACTOR
    counts = tuple((lv, _count(params, alpha, lv, scan)) for lv in (args[4] if counted else ()))
    if counted:
        _keep_counting_scan((params, alpha, grid_factor), scan)
    pts = points_from_scan(params, alpha, scan)
    bps = scan.bps
    near = []
    if scan.near_misses:
        qs = np.array([m[0] for m in scan.near_misses])
        _K, _Kq, Ka = problem.values(params, float(alpha), qs, derivative="both", rtol=SCAN_RTOL)
        Ka = np.atleast_1d(np.asarray(Ka, dtype=complex))
        for (qm, gm, sc), ka in zip(scan.near_misses, Ka):
            near.append((float(qm), float(gm), float(sc), float(ka.imag / qm)))
    rho = tuple(float(bp_distance(np.array([p.q]), bps)[0]) if bps.size else float(p.q) for p in pts)
    qs, ps, sing = branch_points_full(params, alpha)
    qs, ps = np.array(qs, dtype=complex), np.array(ps, dtype=complex)
    sel = (np.array(sing, bool) & np.isfinite(ps) & (qs.real > 0) & (np.abs(qs.imag) < 0.1 * qs.real)
           & (np.abs(qs.imag) > 1e-13 * np.abs(qs)))
    bq, bdq, bp = qs[:0], qs[:0], qs[:0]
    if sel.any():
        bp, bq, _ok, bdq = bp_newton_table(d3_table(params), float(alpha), ps[sel], qs[sel])
    return _SliceData(alpha, tuple(p.q for p in pts), tuple(p.eta_M for p in pts),
                      tuple(p.sign for p in pts), tuple(p.dq_dalpha for p in pts),
                      tuple(p.deta_M_dalpha for p in pts), rho, tuple(near), len(scan.samples.q),
                      tuple(complex(z) for z in bq), tuple(complex(z) for z in bdq),
                      tuple(complex(z) for z in bp), float(scan.q_max), counts)


def _count(params, alpha, level, scan):
    """N of the rigid mass ``level`` = (ηM, κc) at α by the argument principle on ``scan`` (the
    scan it would make itself), None where it cannot be decided (the point is on a line)."""
    e, kappa_c = level
    try:
        return stability_by_argument(params, Fraction(alpha), e, kappa_c=kappa_c, scan=scan)
    except (OnStabilityBoundary, RuntimeError):  # pragma: no cover
        return None


def local_pool(params):
    """A process pool on this machine's cores ("serial" on one core), its workers forked from a
    process that has built the tables of ``params`` (:func:`prepare_tables`), so that no worker
    builds them again."""
    import concurrent.futures as cf
    import os
    n = min(os.cpu_count() or 1, 8)
    if n < 2:
        return "serial"
    prepare_tables(params)
    return cf.ProcessPoolExecutor(max_workers=n)


@contextlib.contextmanager
def executor_for(params, executor):
    """``executor`` as given, or for None a :func:`local_pool` for the duration of the block
    (shut down after it).

    Examples
    --------
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> with executor_for(P, "serial") as ex:
    ...     ex
    'serial'
    """
    own = local_pool(params) if executor is None else None
    try:
        yield own or executor
    finally:
        shutdown_pool(own)


def _slice_alphas(lo: Fraction, hi: Fraction, step: Fraction):
    n = max(2, int(math.ceil((hi - lo) / step)))
    return [lo + (hi - lo) * Fraction(k, n) for k in range(n + 1)]


def _near_miss_alphas(data, lo, hi):
    """Extra slices where an extremum of Im K/q in q is predicted to touch zero between slices
    (to first order in α): a closed branch may be born there."""
    out = []
    al = [d.alpha for d in data]
    for j, d in enumerate(data):
        gap_l = float(d.alpha - al[j - 1]) if j > 0 else 0.0
        gap_r = float(al[j + 1] - d.alpha) if j + 1 < len(al) else 0.0
        for qm, gm, sc, ga in d.near:
            if ga == 0 or not math.isfinite(ga):
                continue
            da = -gm / ga
            gap = gap_r if da > 0 else gap_l
            if 0 < abs(da) < 1.5 * gap:
                for f in (1.0, 1.15):
                    a = d.alpha + Fraction(da * f).limit_denominator(10 ** 12)
                    if lo < a < hi:
                        out.append(a)
    # drop near-duplicates of existing slices
    have = sorted(float(a) for a in al)
    res = []
    for a in sorted(set(out)):
        k = np.searchsorted(have, float(a))
        close = any(abs(float(a) - have[i]) < 1e-9 for i in (k - 1, k) if 0 <= i < len(have))
        if not close and not any(abs(float(a) - float(b)) < 1e-9 for b in res):
            res.append(a)
    return res


@dataclass(frozen=True)
class _Special:
    """An α where two singular frequencies cross (or one reaches q = 0, a CV), refined by
    Newton on the tracked branch points; ``width`` is the α-scale of its core at this damping
    (|Im q_b| over the relative speed of the branch points), where K's structure is finest."""

    alpha: float
    q: float
    width: float


def _special_candidates(data, lo, hi):
    """First-order predictions (α, p_i, q_i, p_k, q_k) of the crossings from each slice's branch
    points (k = None: q_i reaching q = 0)."""
    out = []
    al = [float(d.alpha) for d in data]
    for j, d in enumerate(data):
        a = al[j]
        gap_l = a - al[j - 1] if j > 0 else 0.0
        gap_r = al[j + 1] - a if j + 1 < len(al) else 0.0
        qs, dqs = list(d.bp_q), list(d.bp_dq)
        ps = list(d.bp_p) if d.bp_p else [complex(np.nan)] * len(qs)
        for i in range(len(qs)):
            pairs = [(None, -qs[i].real / dqs[i].real if dqs[i].real != 0 else math.inf)]
            for k in range(i + 1, len(qs)):
                dd = (dqs[i] - dqs[k]).real
                pairs.append((k, -(qs[i] - qs[k]).real / dd if dd != 0 else math.inf))
            for k, da in pairs:
                c = a + da
                if (a - 0.5 * gap_l) <= c <= (a + 0.5 * gap_r) and float(lo) < c < float(hi):
                    pk = (ps[k], qs[k] + dqs[k] * da) if k is not None else (None, None)
                    out.append((c, ps[i], qs[i] + dqs[i] * da, pk[0], pk[1]))
        # pairs seen on different slices: a branch point born between two slices (e.g. the
        # mirror of one that went through q = 0) can cross one that was there before
        if j + 1 < len(data):
            nxt = data[j + 1]
            b = al[j + 1]
            ps2 = list(nxt.bp_p) if nxt.bp_p else [complex(np.nan)] * len(nxt.bp_q)
            for i in range(len(qs)):
                for k in range(len(nxt.bp_q)):
                    qk, dqk = nxt.bp_q[k], nxt.bp_dq[k]
                    dd = (dqs[i] - dqk).real
                    if dd == 0:
                        continue
                    c = (qk.real - qs[i].real + dqs[i].real * a - dqk.real * b) / dd
                    if a < c < b and float(lo) < c < float(hi):
                        out.append((c, ps[i], qs[i] + dqs[i] * (c - a), ps2[k], qk + dqk * (c - b)))
    return out


def _refine_special(T, c, p1, q1, p2, q2, iters=12):
    """Newton in α on Re(q_b1(α) − q_b2(α)) = 0 (or Re q_b1(α) = 0 when p2 is None), the branch
    points followed by Newton on d3 = ∂d3/∂p = 0; a :class:`_Special` or None."""
    pair = p2 is not None
    p = np.array([p1, p2] if pair else [p1], dtype=complex)
    q = np.array([q1, q2] if pair else [q1], dtype=complex)
    if not np.all(np.isfinite(p)):
        return None
    for _ in range(iters):
        pn, qn, ok, dq = bp_newton_table(T, c, p, q)
        if not ok.all():
            return None
        h = (qn[0] - qn[1]).real if pair else qn[0].real
        dh = (dq[0] - dq[1]).real if pair else dq[0].real
        if dh == 0 or not math.isfinite(dh):
            return None
        im = float(np.max(np.abs(qn.imag)))
        width = max(im / abs(dh), 1e-15 * c)
        step = -h / dh
        c_new = c + step
        if not c_new > 0 or abs(step) > 0.05 * c:
            return None
        p, q = pn, qn + dq * step
        c = c_new
        if abs(step) <= 1e-3 * width:
            return _Special(c, float(q[0].real), width)
    return None


def _special_points(params, data, lo, hi):
    """α where two singular frequencies cross, or one reaches q = 0 (a CV), each refined to its
    core (:func:`_refine_special`); near-duplicates merged."""
    T = d3_table(params)
    found = []
    for c, p1, q1, p2, q2 in _special_candidates(data, lo, hi):
        sp = _refine_special(T, c, p1, q1, p2, q2)
        if sp is not None and float(lo) < sp.alpha < float(hi):
            found.append(sp)
    # a core wider than the seeding step needs no ladder (and a "crossing" of a branch point
    # with itself, seen on two slices, comes out with a huge width)
    found = sorted((sp for sp in found if sp.width < MAX_CORE_WIDTH), key=lambda s: s.alpha)
    out = []
    for sp in found:
        if out and abs(sp.alpha - out[-1].alpha) <= 10 * min(sp.width, out[-1].width) + 1e-15:
            continue
        out.append(sp)
    return out


def _ladder_alphas(specials, step, lo, hi, have, ratio=LADDER_RATIO):
    """Slices at α_c ± w·R^k (R = ``ratio``, k = 0, 1, … up to the slice step) around
    every special point:
    from the core of the crossing (w its width) out to the seeding slices, so that the
    continuation meets a complete scan on every scale of the structure."""
    res = []
    for sp in specials:
        off = sp.width
        while off < float(step):
            for sgn in (-1, 1):
                a = sp.alpha + sgn * off
                if float(lo) < a < float(hi):
                    res.append(Fraction(a))
            off *= ratio
    have = set(have)
    return sorted(a for a in set(res) if a not in have)


#: complete slice scans made in this process, by (params, α, grid factor) — a pure function of
#: them: a search that moves on in chunks (their common ends) or a second call on the same range
#: takes them from here
_SCANNED: dict = {}
_SCANNED_MAX = 4096


#: slice scans started ahead by :func:`prefetch`, by the key of :data:`_SCANNED`: their futures
_PENDING: dict = {}
register("instability.slices: complete slice scans", _SCANNED.clear, lambda: len(_SCANNED))
register("instability.slices: prefetched slice scans", _PENDING.clear, lambda: len(_PENDING))


def _item(params, a, gf, problem):
    """The work item of :func:`_slice_job` and its key in :data:`_SCANNED` (for a rigid mass
    the 3-tuple (params, α, grid factor); the traced problem is added for other vehicles)."""
    if problem.passes_through:
        return (params, a, gf), (params, a, gf)
    return (params, a, gf, problem), (params, a, gf) + problem.key


def prefetch(params, lo, hi, step, gf, executor, problem=RIGID, counts=None) -> None:
    """Start the seeding slice scans of the window [lo, hi] (``step``, grid factor ``gf``) on
    ``executor`` without waiting: for a search that knows it needs them next, so that its
    workers take them while this process waits for other work; :func:`_scans` collects them.
    ``counts`` (rigid mass only): {α: levels} of seeding slices whose scans also count N of
    the rigid masses ``levels`` ((ηM, κc), …) by the argument principle (:func:`slice_count`);
    with "serial" those slices are scanned now, the others are left to :func:`_scans`."""
    counts = counts if counts and problem.passes_through else {}
    serial = executor is None or executor == "serial"
    for a in _slice_alphas(lo, hi, step):
        item, key = _item(params, a, gf, problem)
        if key in _SCANNED or key in _PENDING or (serial and a not in counts):
            continue
        if a in counts:
            item = (params, a, gf, RIGID, tuple(counts[a]))
        if serial:
            _store({key: _slice_job(item)})
        else:
            _PENDING[key] = executor.submit(_slice_job, item)


def slice_count(params, alpha, gf, level):
    """N of the rigid mass ``level`` = (ηM, κc) at the slice α counted on its scan (see
    :func:`prefetch`): by the slice job that made the scan, or, for a level it was not asked
    for, on that scan kept in this process (:data:`_COUNTING_SCANS`; the same count the job
    would have made); None when neither is here (or the count could not decide)."""
    key = (params, alpha, gf)
    d = _SCANNED.get(key)
    counted = dict(d.counts) if d is not None else {}
    if level in counted:
        return counted[level]
    scan = _COUNTING_SCANS.get(key)
    if scan is None:
        return None
    _COUNTING_SCANS.move_to_end(key)
    return _count(params, alpha, level, scan)


#: the raw scans of the slices that counted N (two or three per chunk of a mass search), the
#: most recent ones made in this process up to :data:`_COUNTING_SAMPLES_MAX` samples in all (72
#: bytes a sample: about 36 MB; some 500 scans at damping 1e-4, 55 at 1e-10), by the key of
#: :data:`_SCANNED`: a mass search for another level on the same track (another ηM, another
#: contact spring — K is the track's) counts on them instead of scanning its count points again
_COUNTING_SCANS: collections.OrderedDict = collections.OrderedDict()
_COUNTING_SAMPLES_MAX = 500_000
register("instability.slices: scans kept for argument counts", _COUNTING_SCANS.clear,
         lambda: len(_COUNTING_SCANS))


def _keep_counting_scan(key, scan) -> None:
    """Keep the raw ``scan`` of a counting slice (:data:`_COUNTING_SCANS`, the least recent
    dropped while the samples kept exceed the budget)."""
    _COUNTING_SCANS[key] = scan
    _COUNTING_SCANS.move_to_end(key)
    kept = sum(s.samples.q.size for s in _COUNTING_SCANS.values())
    while kept > _COUNTING_SAMPLES_MAX and len(_COUNTING_SCANS) > 1:
        _k, old = _COUNTING_SCANS.popitem(last=False)
        kept -= old.samples.q.size


def _store(done: dict) -> None:
    """Keep the scans ``done`` (key → data) in :data:`_SCANNED` (cleared when it is full)."""
    if len(_SCANNED) + len(done) > _SCANNED_MAX:
        _SCANNED.clear()
    _SCANNED.update(done)


def _prefetched(key):
    """The result of a prefetched scan (None when there is none, or it was cancelled with its
    pool: then it is scanned again)."""
    f = _PENDING.pop(key, None)
    try:
        return None if f is None else f.result()
    except concurrent.futures.CancelledError:
        return None


def _scans(params, alphas, gf, executor, progress, desc, problem=RIGID):
    """The slice scans at ``alphas`` (:func:`_slice_job`), those not made (or started) before on
    ``executor``."""
    items = {a: _item(params, a, gf, problem) for a in alphas}
    have = {a: _SCANNED.get(key) or _prefetched(key) for a, (_i, key) in items.items()}
    todo = [a for a, d in have.items() if d is None]
    for a, d in zip(todo, run_jobs(_slice_job, [items[a][0] for a in todo], executor,
                                   progress, desc)):
        have[a] = d
    # (a prefetched scan is kept too: its counts are looked up after this call)
    _store({items[a][1]: have[a] for a in alphas if items[a][1] not in _SCANNED})
    return [have[a] for a in alphas]


def all_slices(params, lo, hi, step, gf, ratio, executor, progress, problem=RIGID):
    """The complete slice scans of the lines: seeding slices every ``step``, ladders down to the
    cores of singular-frequency crossings, near-miss slices (up to three rounds)."""
    alphas = _slice_alphas(lo, hi, step)
    data = _scans(params, alphas, gf, executor, progress, "instability slices", problem)
    data.sort(key=lambda d: d.alpha)
    special = _special_points(params, data, lo, hi)
    extra = _ladder_alphas(special, step, lo, hi, [d.alpha for d in data], ratio)
    data += _scans(params, extra, gf, executor, progress, "crossing slices", problem)
    for _ in range(3):
        data.sort(key=lambda d: d.alpha)
        extra = _near_miss_alphas(data, lo, hi)
        if not extra:
            break
        data += _scans(params, extra, gf, executor, progress, "near-miss slices", problem)
    data.sort(key=lambda d: d.alpha)
    return data
