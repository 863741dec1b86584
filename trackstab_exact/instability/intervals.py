"""Intervals of instability of a mass ηM: the certified crossings of the level ηM by the traced
branches, N between them (branch formula = argument principle = crossing directions)."""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
from typing import ClassVar
from fractions import Fraction
import math

import mpmath

from .level_crossing import CrossingNotCertified
from .level_crossing import certify_level_crossing
from trackstab_exact.params import TrackParams
from trackstab_exact.progress import resolve as _resolve_progress
from trackstab_exact.results import SequenceResult, TableMixin

from .argument import OnStabilityBoundary, stability_by_argument
from .checks import check_mass_search
from .crossings import level_events, through_solved_crossings
from trackstab_exact.errors import IncompleteResultError
from .lines import instability_lines
from .settings import GUARANTEE_INTERVALS
from .slices import executor_for
from trackstab_exact.core.jobs import run_jobs


@dataclass(frozen=True)
class UnstableInterval:
    """An α-interval of instability at fixed ηM with ``N`` unstable mass-induced frequencies.

    ``lo_err`` / ``hi_err`` bound the error of each end (Krawczyk boxes of the level crossing;
    0 at an end of the searched range, which is exact)."""

    alpha_lo: object
    alpha_hi: object
    N: int
    lo_err: float = 0.0
    hi_err: float = 0.0

    guarantee: ClassVar[str] = ("certified: each end within lo_err / hi_err (Krawczyk boxes; an end of the "
                                "searched range is exact); N as checked by UnstableIntervals")


@dataclass(frozen=True)
class UnstableIntervals(SequenceResult, TableMixin):
    """Result of :func:`unstable_intervals`: every α-interval of instability in the range.

    ``intervals`` are maximal intervals of constant N > 0; ``checked`` is True when the count
    inside every interval was confirmed by the argument principle (:func:`stability`) and every
    jump of N equals the certified direction of its crossing (±2); ``complete`` is True when
    the instability lines behind it have no unresolved piece (see ``unresolved``);
    ``guarantee`` says what the ends and the counts rest on; it starts with the kind of the
    whole result (a-posteriori, docs/precision.md).
    """

    params: TrackParams
    eta_M: Fraction
    alpha_range: tuple
    intervals: tuple
    digits: int
    checked: bool
    lines: object = field(default=None, repr=False, compare=False)
    complete: bool = True
    unresolved: tuple = ()
    guarantee: str = ""
    kappa_c: Fraction | None = None
    vehicle: object = None  # a vehicle other than a rigid mass (eta_M is then its static mass)

    table_title = "unstable α-intervals"

    items_field = "intervals"

    def table_rows(self):
        d = self.digits

        def fmt(x):
            return mpmath.nstr(x, d) if isinstance(x, mpmath.mpf) else x

        return [{"alpha_lo": fmt(iv.alpha_lo), "lo_err": iv.lo_err, "alpha_hi": fmt(iv.alpha_hi),
                 "hi_err": iv.hi_err, "N": iv.N, **self.range_marks(iv)} for iv in self.intervals]

    def range_marks(self, interval: UnstableInterval) -> dict:
        """Whether an end of ``interval`` is an end of the searched α-range (exact, error 0) and
        not a crossing — the instability goes on beyond it: ``lo_is_range_start``,
        ``hi_is_range_end`` (columns of the table)."""
        lo, hi = self.alpha_range
        return {"lo_is_range_start": interval.lo_err == 0 and float(interval.alpha_lo) == float(lo),
                "hi_is_range_end": interval.hi_err == 0 and float(interval.alpha_hi) == float(hi)}

    def _physical_exact(self, idx) -> list:
        """The ends behind the rounded cells (``to_physical`` gives their speeds to ``digits``)."""
        return [{"alpha_lo": self.intervals[i].alpha_lo, "alpha_hi": self.intervals[i].alpha_hi} for i in idx]


def _argument_count(params, alpha: float, e: float, kappa_c=None, problem=None):
    """N by the argument principle at α on the contact ``kappa_c`` (for ``problem``; None where
    it cannot be decided)."""
    try:
        return stability_by_argument(params, Fraction(alpha), e, kappa_c=kappa_c, problem=problem)
    except (OnStabilityBoundary, RuntimeError):  # pragma: no cover
        return None


def _argument_job(item):
    """:func:`_argument_count` on a work item (params, α, e, κc[, problem]) (a pure function: any
    executor)."""
    return _argument_count(*item)


@dataclass
class EndCounts:
    """Argument-principle counts just inside the ends of a searched range, handed from one
    chunk of an upward search to the next (:func:`events_and_intervals`): ``lo`` (α, N), when
    given, stands for the count just inside the lower end (the previous chunk's ``hi``: no
    crossing lies between the two points, N is the same there); ``hi`` is filled in."""

    lo: tuple | None = None
    hi: tuple | None = None


def _interval_counts(params, e: float, cuts, lines, check: bool, executor=None, ends=None, known=None):
    """N on each interval between consecutive cuts: the branch count, confirmed by the
    argument principle at the midpoint (``check``), and at both ends of the range (just inside
    them: a level crossing missed in the first or last interval would show there; the lower
    one from ``ends.lo`` when given, see :class:`EndCounts`); the argument
    counts run on ``executor`` (see :func:`~trackstab_exact.core.jobs.run_jobs`), those that
    ``known`` holds excepted: argument-principle counts made on the slice scans at the range's
    ends ("lo", "hi") and at its exact middle ("mid", standing for the midpoint count of the
    span that holds it, :func:`_stand_ins`) — the same count at a point of the same interval.  Returns
    (counts, first_bad): the lowest α from which a count disagrees (inf if none)."""
    spans = list(zip(cuts[:-1], cuts[1:]))
    by_branches = lines.problem.kind != "real"  # else the count needs points outside the window
    counts = [lines.unstable_count(0.5 * (a0 + a1), e) if by_branches else None for a0, a1 in spans]
    if not check and by_branches:
        return counts, math.inf
    at = [k for k, (a0, a1) in enumerate(spans) if a1 - a0 > 1e-15 * a1 or not by_branches]
    pts = [0.5 * (spans[k][0] + spans[k][1]) for k in at]
    known_lo = ends.lo if ends is not None and ends.lo is not None and ends.lo[1] is not None else None
    lo_pt = cuts[0] + 1e-9 * (cuts[1] - cuts[0])
    hi_pt = cuts[-1] - 1e-9 * (cuts[-1] - cuts[-2])
    pts += ([] if known_lo else [lo_pt]) + [hi_pt]
    extra = () if lines.problem.kind == "rigid" else (lines.problem,)
    got = _counts_at(params, e, pts, lines.kappa_c, extra, executor,
                     _stand_ins(known, (cuts[0], cuts[-1]), [spans[k] for k in at], not known_lo))
    if known_lo:
        got = got[:-1] + [known_lo[1], got[-1]]
    if ends is not None:
        ends.hi = (hi_pt, got[-1])
    bad = math.inf
    if not by_branches:  # the argument principle is the count (checked by the crossing directions)
        counts = [Na if Na is not None else 0 for Na in got[:len(spans)]]
        bad = min([math.inf] + [cuts[k] for k, Na in zip(at, got) if Na is None])
    for k, Na in zip(at, got):
        if Na != counts[k]:
            bad = min(bad, cuts[k])
            counts[k] = Na if Na is not None else counts[k]
    if got[-2] != counts[0]:
        bad = min(bad, cuts[0])
    if got[-1] != counts[-1]:
        bad = min(bad, cuts[-2])
    return counts, bad


def _stand_ins(known, rng, spans, with_lo) -> dict:
    """{index into the count points: N} of the points ``known`` stands for (see
    :func:`_interval_counts`: the midpoints of ``spans``, then the lower end when asked for, then
    the upper).  The count at the middle of the range ``rng`` stands for the midpoint of the span
    that holds it well inside (farther than 10⁻⁹ of the range from its ends, the crossings there).

    >>> _stand_ins({"mid": 2, "hi": 0}, (0.4, 0.5), [(0.4, 0.43), (0.43, 0.5)], False)
    {1: 2, 2: 0}
    """
    known = {k: v for k, v in (known or {}).items() if v is not None}
    out = {}
    if "mid" in known and spans:
        lo, hi = rng
        mid, margin = 0.5 * (lo + hi), 1e-9 * (hi - lo)
        k = next((k for k, (a0, a1) in enumerate(spans) if a0 + margin < mid < a1 - margin), None)
        if k is not None:
            out[k] = known["mid"]
    n_mid = len(spans)
    if with_lo and "lo" in known:
        out[n_mid] = known["lo"]
    if "hi" in known:
        out[n_mid + int(with_lo)] = known["hi"]
    return out


def _counts_at(params, e, pts, kappa_c, extra, executor, given) -> list:
    """The argument-principle counts at ``pts``: those in ``given`` (index → N) as they are, the
    others as jobs on ``executor``."""
    todo = [i for i in range(len(pts)) if i not in given]
    got = run_jobs(_argument_job, [(params, pts[i], e, kappa_c) + extra for i in todo], executor, False,
                   "argument counts")
    out = dict(given)
    out.update(zip(todo, got))
    return [out[i] for i in range(len(pts))]


def _who(eta_M, lines):
    """The (eta_M, kappa_c) arguments that name the lines' vehicle to certify_level_crossing."""
    if lines.problem.kind == "rigid":
        return eta_M, lines.kappa_c
    return lines.problem.vehicle, None


def events_and_intervals(params, eta_M: Fraction, lo, hi, lines, digits, check=True, executor=None,
                         ends=None, known=None):
    """Level crossings ηM_k(α) = ηM on the traced branches → intervals of constant N.

    Every crossing that bounds an interval is certified (Krawczyk, :func:`certify_level_crossing`)
    and its direction (±2) must equal the jump of N there (the argument-principle counts run on
    ``executor``; ``ends``: :class:`EndCounts`; ``known``: counts made on slice scans, see
    :func:`_interval_counts`).  Returns (intervals, first_bad,
    events, crossings): ``first_bad`` is the lowest α from which the counts or the crossing
    directions disagree (inf when everything agrees)."""
    e = float(eta_M)
    solved = {}
    events, failed = level_events(params, e, lo, hi, lines, solved)
    cuts = [float(lo)] + [ev.alpha for ev in events] + [float(hi)]
    counts, bad = _interval_counts(params, e, cuts, through_solved_crossings(lines, solved, e), check,
                                   executor, ends, known)
    bad = min([bad] + failed)  # above an unsolved crossing nothing is known
    crossings = {}

    def crossing(i):  # the event between intervals i-1 and i
        if i not in crossings:
            ev = events[i - 1]
            try:
                who, kc = _who(eta_M, lines)
                crossings[i] = certify_level_crossing(params, who, ev.alpha, ev.q, digits=digits or 15,
                                                      kappa_c=kc)
            except CrossingNotCertified:
                crossings[i] = None
        return crossings[i]

    def end(i):
        if i == 0:
            return Fraction(lo), 0.0
        if i == len(cuts) - 1:
            return Fraction(hi), 0.0
        c = crossing(i)
        if c is None:
            return events[i - 1].alpha, math.inf
        return (c.alpha if digits is not None else float(c.alpha)), c.alpha_err

    for i in range(1, len(counts)):
        jump = counts[i] - counts[i - 1]
        if jump != 0 or counts[i] > 0 or counts[i - 1] > 0:
            c = crossing(i)
            if c is None or c.dN != jump:
                bad = min(bad, cuts[i])
    intervals = []
    i = 0
    while i < len(counts):
        if counts[i] <= 0:
            i += 1
            continue
        j = i
        while j + 1 < len(counts) and counts[j + 1] == counts[i]:
            j += 1
        (a0, e0), (a1, e1) = end(i), end(j + 1)
        intervals.append(UnstableInterval(a0, a1, int(counts[i]), e0, e1))
        i = j + 1
    return intervals, bad, events, crossings


def unstable_intervals(params, eta_M, alpha_range=(Fraction(1, 20), 5), *, digits=15, executor=None,
                       progress=None, slice_step="0.005", strict=False, kappa_c=None) -> UnstableIntervals:
    """Every α-interval of instability of a mass ηM in ``alpha_range`` (Secs. 3.2, 5.3–5.4).

    The instability lines are traced in the window ηM_k ≤ ηM; their crossings of the level ηM
    are certified (Krawczyk in (α, q), :mod:`trackstab_exact.instability.level_crossing`) and give each end
    with a proven error bound (``lo_err``/``hi_err``); N between crossings is the branch count,
    confirmed by the argument principle and by the certified crossing directions.  Intervals
    are maximal intervals of constant N > 0.  They can be very narrow at low damping (widths
    ~1e-8 at damping 1e-10 next to crossings of singular frequencies); the slices reach down to
    the cores of those crossings.

    ``kappa_c`` (None: rigid contact) is the stiffness κc of a linear contact spring between the
    mass and the rail: the level crossings, their Krawczyk boxes and the argument-principle
    counts are those of π − 2ηM q²(K + π/(2κc)) (:mod:`~trackstab_exact.instability.contact`).
    ``eta_M`` may be a vehicle (:class:`~trackstab_exact.TwoMassOscillator`, or a RigidMass):
    the same analysis then runs on its effective flexibility
    (:mod:`~trackstab_exact.instability.problem`).

    ``strict=True`` raises :class:`IncompleteResultError` when a trace could not be resolved or
    the counts disagree; otherwise the result says so (``complete`` / ``checked``).

    Examples
    --------
    A mass ηM = 15 on Case 4 at damping 0.01 is unstable (N = 2) from α ≈ 0.56678 to the end of
    the searched range:

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> u = unstable_intervals(P, 15, ("0.5", "0.6"), digits=10, executor="serial")
    >>> [(round(float(i.alpha_lo), 10), float(i.alpha_hi), i.N) for i in u.intervals]
    [(0.5667752761, 0.6, 2)]
    >>> u.range_marks(u.intervals[0])
    {'lo_is_range_start': False, 'hi_is_range_end': True}
    """
    a = check_mass_search(params, eta_M, alpha_range, digits, kappa_c)
    params, e, lo, hi, digits = a.params, a.eta_M, a.lo, a.hi, a.digits
    contact = a.problem.contact
    progress = _resolve_progress(progress)
    with executor_for(params, executor) as ex:
        lines = instability_lines(params, (lo, hi), e, executor=ex, progress=progress,
                                  slice_step=slice_step, vehicle=a.problem.vehicle)
        ivs, bad, _ev, _cr = events_and_intervals(params, e, lo, hi, lines, digits, executor=ex)
    ok = bad == math.inf
    res = UnstableIntervals(params, e, (lo, hi), tuple(ivs), digits, ok, lines, lines.complete,
                            lines.unresolved, GUARANTEE_INTERVALS, contact.kappa_c,
                            None if a.problem.kind == "rigid" else a.problem.vehicle)
    if strict and not (ok and lines.complete):
        raise IncompleteResultError(_incomplete_message(lines, ok), res)
    return res


def _incomplete_message(lines, ok):
    parts = []
    if lines.unresolved:
        parts.append(f"{len(lines.unresolved)} trace(s) stalled even in ball arithmetic, first at "
                     f"α = {lines.unresolved[0].alpha:.12g}, q = {lines.unresolved[0].q:.6g}")
    if lines.unmatched:
        parts.append(f"{lines.unmatched} slice crossing(s) matched no scanned point")
    if not ok:
        parts.append("N from the branches, the argument principle and the crossing directions disagree")
    return "the instability lines are not complete: " + "; ".join(parts)
