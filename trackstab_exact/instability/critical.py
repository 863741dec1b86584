"""The critical velocity of a moving mass (mass_critical_velocity): the lowest certified onset of
instability, searched upward in chunks."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar
from fractions import Fraction
import math

import mpmath

from trackstab_exact.core.numbers import real_arg
from trackstab_exact.errors import IncompleteResultError
from trackstab_exact.params import TrackParams
from trackstab_exact.progress import resolve as _resolve_progress
from trackstab_exact.results import TableMixin

from .checks import check_mass_search

from .intervals import EndCounts, events_and_intervals
from .lines import instability_lines
from .settings import CHUNK_REFINEMENTS, GRID_FACTOR
from .slices import executor_for, prefetch, slice_count


@dataclass(frozen=True)
class MassCriticalVelocity(TableMixin):
    """Critical velocity of a moving mass (Sec. 3.2): the lowest unstable α for a given ηM.

    Attributes
    ----------
    alpha : mpmath.mpf
        The critical velocity ratio, correct to ``digits`` digits (below it the motion is
        stable in the whole searched range, see ``completeness``).
    alpha_err : float
        Proven bound of the error of ``alpha`` (radius of the Krawczyk box of the crossing).
    q : mpmath.mpf
        The real mass-induced frequency at the limit (the root of π − 2ηM q² K that crosses the
        real axis there); ``q_err`` its proven error bound.
    eta_M : Fraction
    digits : int
    unstable_components : int
        Number of mass-induced frequencies with Im q_M < 0 just above ``alpha``.
    error : float
        ``alpha_err`` relative to ``alpha``.
    alpha_range : (Fraction, Fraction)
        The searched range.
    certificate : str
        What was proved about the crossing itself.
    complete : bool
        True when everything below ``alpha`` rests on resolved traces and agreeing counts.
    completeness : str
        How the absence of instability below ``alpha`` was established (and what is not proved).
    """

    params: TrackParams
    eta_M: Fraction
    alpha: object
    q: object
    digits: int
    unstable_components: int
    error: float
    alpha_range: tuple
    alpha_err: float = math.inf
    q_err: float = math.inf
    certificate: str = ""
    complete: bool = False
    completeness: str = ""
    kappa_c: Fraction | None = None
    vehicle: object = None  # a vehicle other than a rigid mass (eta_M is then its static mass)

    guarantee: ClassVar[str] = ("a-posteriori: the crossing is certified (Krawczyk box: alpha_err, q_err, "
                                "certificate), that none lies below it rests on slice scans and "
                                "continuation (completeness, complete)")

    table_title = "critical velocity of the moving mass"

    def table_rows(self):
        row = {"eta_M": self.eta_M, "alpha": mpmath.nstr(self.alpha, self.digits),
               "alpha_err": self.alpha_err, "q": mpmath.nstr(self.q, self.digits),
               "N_above": self.unstable_components, "digits": self.digits,
               "complete": self.complete}
        if self.kappa_c is not None:
            row = {"eta_M": self.eta_M, "kappa_c": self.kappa_c, **{k: v for k, v in row.items() if k != "eta_M"}}
        if self.vehicle is not None:
            row = {"vehicle": self.vehicle.describe(), **row}
        return [row]


def mass_critical_velocity(params, eta_M, alpha_range=(Fraction(1, 20), 5), *, digits=15,
                           executor=None, progress=None, slice_step="0.01",
                           chunk="0.1", strict=True, kappa_c=None) -> MassCriticalVelocity:
    """The lowest α at which a mass ηM moving on the track becomes unstable (Sec. 3.2).

    The range is searched upward in chunks of width ``chunk``: in each, the instability lines
    of the window ηM_k ≤ ηM are traced (complete slice scans every ``slice_step``, ladders of
    slices down to the cores of singular-frequency crossings, continuation with error-bounded
    values of K that escalate to ball arithmetic); the first crossing of the level ηM after
    which N > 0 (confirmed by the argument principle and by the crossing's certified direction)
    is enclosed by a Krawczyk test in (α, q): ``alpha_err`` is a proven bound.

    ``kappa_c`` (None: rigid contact) is the stiffness κc of a linear contact spring between the
    mass and the rail (Eq. 104, errata entry 1): the traced set Im K = 0 is the same, its level
    is ηM = π/(2q²(K + π/(2κc))), and the crossing is certified for π − 2ηM q²(K + π/(2κc))
    (:mod:`~trackstab_exact.instability.contact`); κc → ∞ gives the rigid contact, at the rate
    1/κc.

    With ``strict=True`` (default) a search that rests on an unresolved trace below the answer
    raises :class:`IncompleteResultError` (its ``partial`` holds the result as far as it goes);
    with ``strict=False`` the result is returned with ``complete=False``.

    The slice scans run on ``executor``: None (default) a process pool on this machine's cores,
    forked from a process that has built the parameter set's tables (one core: in this
    process); "serial" in this process; or any ``concurrent.futures``-style executor (see
    :func:`instability_lines`).  The result does not depend on it.

    Raises
    ------
    ValueError
        When the motion is stable in the whole range (or unstable at its lower end).
    IncompleteResultError
        See ``strict``.

    Examples
    --------
    The lowest unstable α of a mass ηM = 15 on Case 4 at damping 0.01, searched in
    [0.5, 0.6] (certified ends; the crossing of :meth:`InstabilityLines.level_crossings`):

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> m = mass_critical_velocity(P, 15, ("0.5", "0.6"), digits=10, executor="serial")
    >>> round(float(m.alpha), 10), m.unstable_components, m.complete
    (0.5667752761, 2, True)
    """
    a = check_mass_search(params, eta_M, alpha_range, digits, kappa_c)
    params, e, lo, hi, digits = a.params, a.eta_M, a.lo, a.hi, a.digits
    problem = a.problem
    progress = _resolve_progress(progress)
    width = real_arg(chunk, "chunk", positive=True)
    with executor_for(params, executor) as ex:
        return _mass_critical_search(params, e, lo, hi, digits, width, ex, progress, slice_step,
                                     strict, problem)


@dataclass
class _SearchStats:
    """What the upward search saw below the onset: slices scanned, unresolved trace ends,
    unmatched slice crossings, whether the counts agreed (branch formula = argument principle),
    and the chunks searched again with finer slices ((a, b, slice step) each)."""

    slices: int = 0
    unresolved: list = field(default_factory=list)
    unmatched: int = 0
    agreed: bool = True
    refined: list = field(default_factory=list)

    @property
    def complete(self) -> bool:
        return not self.unresolved and not self.unmatched and self.agreed


@dataclass(frozen=True)
class _Chunk:
    """The search of one chunk [a, b] with slices every ``step``: its lines, the unstable
    intervals with the first α from which the counts disagree (``bad``), the certified crossings,
    and the counts just inside its ends (``ends``)."""

    a: object
    b: object
    step: object
    lines: object
    intervals: list
    bad: float
    crossings: dict
    ends: EndCounts

    @property
    def onset(self) -> float:
        """The lowest unstable α found in the chunk (inf when there is none)."""
        return float(self.intervals[0].alpha_lo) if self.intervals else math.inf

    @property
    def crossing(self):
        """The certified crossing at the onset (None when there is no onset or it is not one)."""
        first = self.intervals[0].alpha_lo if self.intervals else None
        return next((c for c in self.crossings.values() if c is not None and c.alpha == first), None)

    @property
    def troubled(self) -> bool:
        """Whether what the chunk found at or below its onset (in the whole chunk when there is
        none) rests on a step it could not resolve: counts that disagree, a crossing that was not
        solved or certified, an unresolved trace, an unmatched slice crossing."""
        onset, lines = self.onset, self.lines
        disagree = self.bad <= onset if self.intervals else self.bad < math.inf
        # (a chunk that starts unstable is no crossing of its own: the range's start, or the
        # chunk before missed it)
        uncertified = bool(self.intervals) and self.crossing is None and self.intervals[0].alpha_lo != self.a
        return bool(disagree or uncertified
                    or any(u[0] <= onset for u in lines.unmatched_at)
                    or any(u.alpha <= onset for u in lines.unresolved))


def _mass_critical_search(params, e, lo, hi, digits, width, executor, progress, slice_step, strict,
                          problem):
    a = lo
    stats = _SearchStats()
    below = None  # the count just below a, from the chunk before
    step = real_arg(slice_step, "slice_step", positive=True)
    while a < hi:
        b = min(hi, a + width)
        ch = _refined_chunk(params, e, a, b, lo, hi, step, width, digits, executor, progress, problem,
                            below, stats)
        below = ch.ends.hi
        stats.slices += len(ch.lines.slices)
        if ch.intervals:
            first = ch.intervals[0]
            if first.alpha_lo == a and a == lo:
                raise ValueError(f"the motion is already unstable at the lower end α = {float(lo)} "
                                 "of alpha_range; lower it")
            onset = ch.onset
            # only what lies at or below the onset matters for it (and the count just above)
            stats.agreed &= ch.bad > onset
            stats.unmatched += sum(1 for u in ch.lines.unmatched_at if u[0] <= onset)
            stats.unresolved += [u for u in ch.lines.unresolved if u.alpha <= onset]
            c = ch.crossing
            if c is None:
                raise IncompleteResultError(
                    f"the instability of ηM = {float(e)} starts at α ≈ {onset:.15g} (chunk [{float(a):g}, "
                    f"{float(b):g}]), but that onset is not a certified level crossing (the chunk starts "
                    "unstable, or the Krawczyk test failed there)")
            return _mass_result(params, e, c, first.N, digits, (lo, hi), stats, strict, problem)
        stats.agreed &= ch.bad == math.inf
        stats.unmatched += ch.lines.unmatched
        stats.unresolved += list(ch.lines.unresolved)
        a = b
    if not stats.complete:
        raise IncompleteResultError(
            f"no instability of ηM = {float(e)} found in alpha_range = ({float(lo)}, {float(hi)}), "
            f"but {len(stats.unresolved)} trace(s) stalled and {stats.unmatched} slice crossing(s) "
            "were unmatched" + ("" if stats.agreed else ", and the counts disagree")
            + ": the search is not complete")
    raise ValueError(f"no instability of ηM = {float(e)} in alpha_range = ({float(lo)}, {float(hi)})")


def _refined_chunk(params, e, a, b, lo, hi, step, width, digits, executor, progress, problem, below,
                   stats) -> _Chunk:
    """The search of the chunk [a, b] (:func:`_chunk`); where it is troubled, searched again with
    the slice step halved, up to :data:`CHUNK_REFINEMENTS` times (each a search of its own, from
    its own slices; the last one is the answer, troubled or not; ``stats.refined`` says which)."""
    ch = _chunk(params, e, a, b, lo, hi, step, width, digits, executor, progress, problem, below)
    for k in range(1, CHUNK_REFINEMENTS + 1):
        if not ch.troubled:
            break
        ch = _chunk(params, e, a, b, lo, hi, step / 2 ** k, width, digits, executor, progress, problem,
                    below, ahead=False)
        stats.refined.append((a, b, ch.step))
    return ch


def _chunk(params, e, a, b, lo, hi, step, width, digits, executor, progress, problem, below,
           ahead=True) -> _Chunk:
    """The lines of the chunk [a, b] with slices every ``step``, their crossings of the level ηM
    and the intervals between them (the counts at its ends and middle made on its slice scans);
    the next chunk's slices started on ``executor`` when this one has no branch (``ahead``)."""
    gf = float(GRID_FACTOR)
    prefetch(params, a, b, step, gf, executor, problem.scan_problem, _counted(problem, e, a, b, a == lo))
    lines = instability_lines(params, (a, b), e, executor=executor, progress=progress,
                              slice_step=step, vehicle=problem.vehicle)
    if ahead and not lines.branches and b < hi:  # no crossing here: the next chunk will be needed
        c = min(hi, b + width)
        prefetch(params, b, c, step, gf, executor, problem.scan_problem, _counted(problem, e, b, c, False))
    ends = EndCounts(lo=below)
    ivs, bad, _ev, crossings = events_and_intervals(params, e, a, b, lines, digits, executor=executor,
                                                    ends=ends, known=_known(params, problem, e, a, b, a == lo))
    return _Chunk(a, b, step, lines, ivs, bad, crossings, ends)


def _level(problem, e):
    """The rigid mass (ηM, κc) whose counts the slice scans make (None for other vehicles)."""
    return (float(e), problem.contact.kappa_c) if problem.kind == "rigid" else None


def _counted(problem, e, a, b, first):
    """{α: levels} for :func:`prefetch`: the argument-principle counts of the chunk [a, b] made
    on its slice scans — at b, at the middle (a slice when the chunk has an even number of
    steps), at a for the first chunk (the others take it from the chunk before)."""
    lv = _level(problem, e)
    if lv is None:
        return None
    return {x: (lv,) for x in ([a] if first else []) + [(a + b) / 2, b]}


def _known(params, problem, e, a, b, first):
    """The counts :func:`_counted` asked for, as made (``known`` of :func:`events_and_intervals`)."""
    lv = _level(problem, e)
    if lv is None:
        return None
    gf = float(GRID_FACTOR)
    return {"lo": slice_count(params, a, gf, lv) if first else None,
            "mid": slice_count(params, (a + b) / 2, gf, lv), "hi": slice_count(params, b, gf, lv)}


def _refined_text(refined) -> str:
    """What the completeness text says of the chunks searched again with finer slices."""
    if not refined:
        return ""
    parts = [f"[{float(a):g}, {float(b):g}] with slices every {float(s):g}" for a, b, s in refined]
    return "; searched again (the first search of the chunk was not resolved): " + ", ".join(parts)


def _mass_result(params, e, c, N, digits, rng, stats, strict, problem):
    complete = stats.complete
    counts = ("argument principle = certified crossing directions" if problem.kind == "real" else
              "branch formula = argument principle = certified crossing directions")
    how = (f"{stats.slices} complete slice scans below the onset joined by continuation "
           f"(error-bounded K, escalating to balls); N by {counts}; {len(stats.unresolved)} unresolved trace(s), "
           f"{stats.unmatched} unmatched slice crossing(s); between slices: continuation and "
           "near-miss slices (not a proof)" + _refined_text(stats.refined))
    res = MassCriticalVelocity(params, e, c.alpha, c.q, digits, N, c.alpha_err / float(c.alpha), rng,
                               c.alpha_err, c.q_err, c.guarantee, complete, how, problem.contact.kappa_c,
                               None if problem.kind == "rigid" else problem.vehicle)
    if strict and not complete:
        u = stats.unresolved
        where = f" (first at α = {u[0].alpha:.12g}, q = {u[0].q:.6g})" if u else ""
        raise IncompleteResultError(
            f"the onset α = {float(c.alpha):.15g} was found, but the search below it is not complete: "
            f"{len(u)} trace(s) stalled even in ball arithmetic{where}, {stats.unmatched} slice "
            "crossing(s) unmatched" + ("" if stats.agreed else ", counts disagree")
            + "; pass strict=False to get the result marked incomplete", res)
    return res
