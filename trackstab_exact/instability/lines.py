"""Instability lines: branches joined from the slice scans by continuation (instability_lines,
InstabilityLines, InstabilityBranch, UnresolvedPiece)."""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
from typing import ClassVar
from fractions import Fraction
import math

import numpy as np

from trackstab_exact.core.numbers import real_arg
from trackstab_exact.core.numbers import real_range
from trackstab_exact.params import TrackParams
from trackstab_exact.progress import resolve as _resolve_progress
from trackstab_exact.results import RecordRows, SequenceResult, TableMixin

from .checks import DIGITS_CAP, check_alpha_range, check_digits, check_params
from .problem import RIGID, problem_for, problem_for_contact
from .continuation import TraceSample
from .crossings import LevelEvent, dedupe_events, open_asymptotic_ends, solve_level_crossing
from .joining import Joiner
from trackstab_exact.errors import IncompleteResultError
from .points import polish_point
from .settings import GRID_FACTOR, LADDER_RATIO, UNRESOLVED_ENDS

from .slices import all_slices, executor_for


@dataclass(frozen=True)
class InstabilityBranch:
    """One branch of the instability lines inside the window (Figs. 6, 7, 13–19).

    Attributes
    ----------
    alpha, q, eta_M : numpy arrays
        Samples along the branch in tracing order (α, real mass-induced frequency, ηM).
    sign : numpy array of int
        sign(d Im K/dq) along the branch (constant between folds in α).
    closed : bool
        The branch is a closed curve lying entirely inside the window.
    ends : (str, str)
        How each end behaves: "q->0" (asymptote ηM → ∞ as q → 0 at a fixed α), "K->0"
        (asymptote ηM → ∞ where K(0, q) → 0), "alpha_min"/"alpha_max" (leaves the α-window;
        at "alpha_max" a decreasing ηM is the ηM → 0 as α → ∞ behaviour), "eta_M_max" (leaves the
        window through the top), "closed", or "stalled" (continuation failed; reported, never
        hidden).
    end_alpha : (float, float)
        α at each end (the asymptote's α for "q->0"/"K->0").
    """

    alpha: np.ndarray
    q: np.ndarray
    eta_M: np.ndarray
    sign: np.ndarray
    closed: bool
    ends: tuple
    end_alpha: tuple
    end_brackets: tuple = field(default=(None, None), repr=False, compare=False)

    guarantee: ClassVar[str] = ("convergence check: samples of a predictor–corrector continuation on "
                                "error-bounded K; no bound on each sample")

    @property
    def alpha_min(self) -> float:
        return float(np.min(self.alpha))

    @property
    def alpha_max(self) -> float:
        return float(np.max(self.alpha))

    @property
    def eta_M_min(self) -> float:
        return float(np.min(self.eta_M))

    def __len__(self):
        return len(self.alpha)


@dataclass(frozen=True)
class UnresolvedPiece:
    """Where a traced branch could not be continued (even with ball arithmetic): the branch is
    not known beyond this point.  ``reason``: "stalled" (the corrector fails at the smallest
    step) or "max_steps" (the step budget of one trace was used up)."""

    alpha: float
    q: float
    eta_M: float
    reason: str

    guarantee: ClassVar[str] = "none: a float position where a trace stalled, reported as not known beyond"


@dataclass(frozen=True)
class InstabilityLines(SequenceResult, TableMixin):
    """Result of :func:`instability_lines`: the branches in the α–ηM window.

    ``slices`` are the α of the complete scans that seeded and checked the continuation;
    ``unmatched`` counts slice crossings of a traced branch that could not be resolved there
    and lie near no scanned point (``unmatched_at``: slice α, crossing q, nearest scanned q);
    ``added_at`` lists verified zeros of Im K a trace found on a slice its scan had missed (a
    pair of roots at the tip of a fold closer than the scan's grid); ``unresolved`` lists the
    ends where a trace stalled (:class:`UnresolvedPiece`).  The result is ``complete`` only when
    nothing is unmatched or unresolved.  ``evaluation_tiers`` counts the single-point values of
    K the tracer used per tier (float64, double-double or longdouble, ball arithmetic).
    """

    params: TrackParams
    alpha_range: tuple
    eta_M_max: float
    branches: tuple
    slices: tuple
    unmatched: int = 0
    n_evaluations: int = 0
    digits: int | None = None
    unresolved: tuple = ()
    evaluation_tiers: tuple = ()
    unmatched_at: tuple = ()  # (slice α, crossing q, nearest scanned q) of each unmatched crossing
    added_at: tuple = ()  # (slice α, q): verified zeros a trace found on a slice its scan missed
    kappa_c: Fraction | None = None  # the contact spring whose level ηM the branches carry (None: rigid)
    problem: object = field(default=RIGID, repr=False, compare=False)  # what was traced (Im Q = 0)

    guarantee: ClassVar[str] = ("a-posteriori: complete slice scans joined by continuation with "
                                "error-bounded K (no proof between slices); complete and unresolved say "
                                "what is missing")

    @property
    def complete(self) -> bool:
        """True when every trace resolved its curve and every slice point was matched."""
        return not self.unresolved and self.unmatched == 0

    table_title = "instability branches"

    @property
    def n_branches(self) -> int:
        return len(self.branches)

    @property
    def n_closed(self) -> int:
        return sum(1 for b in self.branches if b.closed)

    items_field = "branches"

    def table_rows(self):
        rows = []
        for i, b in enumerate(self.branches):
            rows.append({"branch": i, "alpha_min": b.alpha_min, "alpha_max": b.alpha_max,
                         "eta_M_min": b.eta_M_min, "closed": b.closed, "start": b.ends[0],
                         "end": b.ends[1], "start_alpha": b.end_alpha[0], "end_alpha": b.end_alpha[1],
                         "points": len(b)})
        return rows

    def sample_records(self):
        """Every sample of every branch (for CSV files of the figures)."""
        rows = []
        for i, b in enumerate(self.branches):
            for a, q, e, s in zip(b.alpha, b.q, b.eta_M, b.sign):
                rows.append({"branch": i, "alpha": float(a), "q": float(q), "eta_M": float(e),
                             "sign_dImK_dq": int(s)})
        return rows

    def to_physical(self, scaling, *, samples: bool = False, load=None):
        """The branches (or, with ``samples=True``, every traced sample) in physical units: the
        speeds of α (``speed_min_kmh``, ``speed_kmh`` …), the masses of ηM (``mass_min_kg``,
        ``mass_kg``) and the frequencies of q (``f_Hz``)
        (:meth:`trackstab_exact.results.TableMixin.to_physical`)."""
        if not samples:
            return TableMixin.to_physical(self, scaling, load=load)
        rows = RecordRows(tuple(self.sample_records()), "instability-line samples")
        return rows.to_physical(scaling, load=load)

    def level_crossings(self, eta_M) -> tuple:
        """The points (α, q) where the traced branches cross the level ηM (0 < ηM ≤ eta_M_max),
        sorted by α: each bracketed by two traced samples, solved along their chord (or by
        bisection on slices where the branch bends too much for it) and by Newton on
        π − 2ηM q² (K(0, q; α) + π/(2κc)) = 0 (the lines' contact; floats, ~1e-15 relative; certify one with
        :func:`trackstab_exact.instability.level_crossing.certify_level_crossing`).  Raises
        :class:`IncompleteResultError` (``partial``: the crossings solved so far) where a
        bracketed crossing cannot be solved: none is dropped (example: :func:`instability_lines`)."""
        e = float(real_arg(eta_M, "eta_M", positive=True))
        if e > self.eta_M_max:
            raise ValueError(f"eta_M = {e:g} is above the window top eta_M_max = {self.eta_M_max:g}")
        found = []
        for b in self.branches:
            E = np.asarray(b.eta_M, dtype=float)
            open_ends = open_asymptotic_ends(b, e)
            if open_ends:
                k = open_ends[0]
                raise IncompleteResultError(
                    f"a branch ends at an asymptote ηM → ∞ ({b.ends[k]}) from ηM = {E[k]:.6g} below "
                    f"the level {e:g} at α = {b.alpha[k]:.12g}: its crossing is not bracketed by samples",
                    tuple(dedupe_events(found)))
            for i in np.nonzero((E[:-1] - e) * (E[1:] - e) < 0)[0]:
                inside, outside = (i, i + 1) if E[i] < e else (i + 1, i)
                pair = ((float(b.alpha[inside]), float(b.q[inside])),
                        (float(b.alpha[outside]), float(b.q[outside])))
                r = solve_level_crossing(self.params, e, *pair, problem=self.problem)
                if r is None:
                    raise IncompleteResultError(
                        f"the crossing of ηM = {e:g} between the traced samples α = {pair[0][0]:.12g} "
                        f"and {pair[1][0]:.12g} could not be solved", tuple(dedupe_events(found)))
                found.append(LevelEvent(*r))
        return tuple(dedupe_events(found))

    def unstable_count(self, alpha, eta_M) -> int:
        """N = 2 Σ −sign over the branch points at α with 0 < ηM_k < ηM (from the traced lines;
        α and ηM must lie inside the window; example: :func:`instability_lines`)."""
        if self.problem.kind == "real":
            raise ValueError("the branch count of an undamped oscillator needs every point of Im K = 0 "
                             "at α, not only the window's: use stability(params, alpha, vehicle)")
        a = float(alpha)
        e = float(eta_M)
        N = 0
        for b in self.branches:
            A, E, S = b.alpha, b.eta_M, b.sign
            for i in range(len(A) - 1):
                a0, a1 = A[i], A[i + 1]
                if (a0 - a) * (a1 - a) < 0 or a1 == a:
                    fr = (a - a0) / (a1 - a0) if a1 != a0 else 0.0
                    ek = math.exp(math.log(E[i]) + fr * (math.log(E[i + 1]) - math.log(E[i])))
                    if ek < e:
                        N += -2 * int(S[i] if fr < 0.5 else S[i + 1])
        return N


def _clip_curve(S, ends, end_alpha, closed, emax):
    """Split a traced curve into the runs inside the window 0 < ηM ≤ emax (InstabilityBranch)."""
    if not S:
        return []
    E = np.array([s.eta_M for s in S])
    inside = (E > 0) & (E <= emax)
    if closed and inside.all():
        return [_branch(S, True, ("closed", "closed"), (S[0].alpha, S[0].alpha))]
    if closed:
        # rotate so that the curve starts outside the window (runs do not wrap around)
        i = int(np.nonzero(~inside)[0][0])
        S = S[i:] + S[1:i + 1]
        E = np.array([s.eta_M for s in S])
        inside = (E > 0) & (E <= emax)
        ends, end_alpha = ("eta_M_max", "eta_M_max"), (S[0].alpha, S[-1].alpha)
    out = []
    n = len(S)
    i = 0
    while i < n:
        if not inside[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and inside[j + 1]:
            j += 1
        run = list(S[i:j + 1])
        e0, a0 = (ends[0], end_alpha[0]) if i == 0 else ("eta_M_max", None)
        e1, a1 = (ends[1], end_alpha[1]) if j == n - 1 else ("eta_M_max", None)
        if i > 0:
            run.insert(0, _level_point(S[i - 1], S[i], emax))
            a0 = run[0].alpha
        if j < n - 1:
            run.append(_level_point(S[j], S[j + 1], emax))
            a1 = run[-1].alpha
        out.append(_branch(run, False, (e0, e1), (a0, a1)))
        i = j + 1
    return out


def _level_point(s0, s1, level):
    """Point of the segment s0–s1 where ηM = level (log-linear interpolation)."""
    l0 = math.log(s0.eta_M) if s0.eta_M > 0 else -700.0
    l1 = math.log(s1.eta_M) if s1.eta_M > 0 else -700.0
    lv = math.log(level)
    fr = (lv - l0) / (l1 - l0) if l1 != l0 else 0.0
    fr = min(max(fr, 0.0), 1.0)
    inside, outside = (s0, s1) if s0.eta_M <= level else (s1, s0)
    return TraceSample(s0.alpha + fr * (s1.alpha - s0.alpha), s0.q + fr * (s1.q - s0.q), level,
                   s0.sign if fr < 0.5 else s1.sign, s0.K, (inside, outside))


def _branch(run, closed, ends, end_alpha):
    brackets = tuple(None if s.bracket is None else tuple((b.alpha, b.q) for b in s.bracket)
                     for s in (run[0], run[-1]))
    return InstabilityBranch(np.array([s.alpha for s in run]), np.array([s.q for s in run]),
                             np.array([s.eta_M for s in run]), np.array([s.sign for s in run], dtype=int),
                             closed, tuple(ends), tuple(float(a) for a in end_alpha), brackets)


def instability_lines(params, alpha_range, eta_M_max, *, digits=None, executor=None, progress=None,
                      slice_step="0.005", grid_factor=GRID_FACTOR, eta_cap_factor=100,
                      ladder_ratio=LADDER_RATIO, kappa_c=None, vehicle=None):
    """The branches of the instability lines in the window α ∈ alpha_range, 0 < ηM ≤ eta_M_max.

    Parameters
    ----------
    params : TrackParams (damped)
    alpha_range : (lo, hi)
        α-window, 0 < lo < hi.
    eta_M_max : number
        Upper ηM of the window (the paper's figures use 10⁴ at low damping).
    digits : int or None
        None: float samples.  An int: every sample is re-solved at its α in ball arithmetic
        (Newton on Im K = 0) to ``digits`` digits (the arrays stay float64).
    executor : concurrent.futures.Executor, "serial" or None
        Runs the slice scans (pure picklable work items ``_slice_job((params, α, grid_factor))``);
        None → a local process pool; a dask.distributed ``Client.get_executor()`` works the same
        way (only ``submit`` and ``concurrent.futures.as_completed`` are used).  Use processes,
        not threads: python-flint's working precision is process-global.
    progress : bool or None
        tqdm progress bar over the slices (None: the session default, off in library calls;
        see :mod:`trackstab_exact.progress`).
    slice_step : number
        Spacing of the seeding slices (default 0.005); slices are added where a closed branch
        may be born between them (near-miss test of the scans).
    eta_cap_factor : number
        Branches are followed up to ηM = eta_cap_factor·eta_M_max before they count as leaving
        the window through the top (and their asymptote is classified there).
    ladder_ratio : number > 1
        Ratio of consecutive rungs of the ladders of slices around the cores of singular-frequency
        crossings (α_c ± w·R^k, w the core width, up to the slice step; default
        :data:`LADDER_RATIO`).  Like ``slice_step`` and ``grid_factor`` a sampling parameter:
        the refinement tests check that √R gives the same lines.
    kappa_c : number or None
        Contact-spring stiffness κc (None: the rigid contact).  The branches are the same set
        Im K = 0; each point carries the level of a mass on that spring,
        ηM = π/(2q²(K + π/(2κc))) (:mod:`~trackstab_exact.instability.contact`), so that the
        window, the seeds and the ends are those of the spring's lines (branches with K < 0
        enter the window where K > −π/(2κc)).
    vehicle : TwoMassOscillator or None
        A vehicle other than a rigid mass: the branches are those of Im Q = 0, Q = r(q)(K + c)
        its effective flexibility, and their level is in units of its static mass
        (:mod:`~trackstab_exact.instability.problem`; the vehicle's crossings lie at the level
        of its total mass).  A RigidMass here stands for its contact.

    Returns
    -------
    InstabilityLines

    Notes
    -----
    Seeds: every point of a slice scan inside the window (and points above it whose ηM-slope
    could bring them in before the next slice).  Each seed is continued in both directions
    (pseudo-arclength / local parametrization in the coordinates of the module docstring);
    every crossing of another slice is matched against that slice's points, so every scanned
    point is used once and a branch that returns to its seed is closed.

    Examples
    --------
    The lines of Case 4 at damping 0.01 for 0.5 ≤ α ≤ 0.6 below ηM = 20: one branch, entering
    the window at ηM ≈ 10.2; a mass ηM = 15 crosses it once and is unstable (N = 2) beyond:

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> L = instability_lines(P, ("0.5", "0.6"), 20, digits=10)
    >>> L.n_branches, L.complete, round(L.branches[0].eta_M_min, 6)
    (1, True, 10.212653)
    >>> [(round(c.alpha, 8), round(c.q, 8)) for c in L.level_crossings(15)], L.unstable_count("0.59", 15)
    ([(0.56677528, 0.10993804)], 2)
    """
    params = check_params(params)
    progress = _resolve_progress(progress)
    lo, hi = real_range(alpha_range, "alpha_range", positive=True)
    check_alpha_range(lo, hi)
    emax = float(real_arg(eta_M_max, "eta_M_max", positive=True))
    step = real_arg(slice_step, "slice_step", positive=True)
    gf = float(grid_factor)
    cap = float(real_arg(eta_cap_factor, "eta_cap_factor", positive=True))
    digits = check_digits(digits, allow_none=True, cap=DIGITS_CAP - 10)  # samples polished at digits + 10
    ratio = float(real_arg(ladder_ratio, "ladder_ratio", positive=True))
    if not ratio > 1:
        raise ValueError(f"ladder_ratio must be > 1, got {ladder_ratio}")
    problem = problem_for_contact(kappa_c) if vehicle is None else problem_for(vehicle, kappa_c)
    with executor_for(params, executor) as ex:
        data = all_slices(params, lo, hi, step, gf, ratio, ex, progress, problem.scan_problem)
    return _lines_from_slices(params, lo, hi, emax, data, cap, digits, progress, problem)


def _lines_from_slices(params, lo, hi, emax, data, cap, digits=None, progress=False, problem=RIGID):
    """The instability lines from the complete slice scans ``data`` (rigid-contact levels, moved
    to ``contact``): every seed traced (:class:`_Joiner`), the curves clipped to the window,
    their unresolved ends reported."""
    data = [problem.shifted_slice(d) for d in data]
    joiner = Joiner(params, lo, hi, emax, data, cap, problem)
    seeds = joiner.seeds()
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(seeds), desc="tracing branches", leave=False)
    for (j, k) in seeds:
        if bar:
            bar.update(1)
        if (j, k) not in joiner.owner:
            joiner.add_seed(j, k)
    if bar:
        bar.close()
    branches, unresolved = [], []
    for c in joiner.curves:
        S = c.samples
        for end, s_end in ((c.ends[0], S[0]), (c.ends[1], S[-1])):
            if end in UNRESOLVED_ENDS:
                unresolved.append(UnresolvedPiece(float(s_end.alpha), float(s_end.q),
                                                  float(s_end.eta_M), end))
        if digits is not None:
            S = _polish_samples(params, S, digits, problem)
        branches.extend(_clip_curve(S, c.ends, c.end_alpha, c.closed, emax))
    branches.sort(key=lambda b: (b.alpha_min, b.eta_M_min))
    tracer = joiner.tracer
    return InstabilityLines(params, (lo, hi), emax, tuple(branches), tuple(d.alpha for d in data),
                            joiner.n_unmatched, tracer.n_eval, digits, tuple(unresolved),
                            tuple(tracer.tiers[1:]), tuple(joiner.unmatched_at), tuple(joiner.added_at),
                            problem.contact.kappa_c, problem)


def _polish_samples(params, S, digits, problem=RIGID):
    out = []
    for s in S:
        try:
            p = polish_point(params, Fraction(s.alpha), s.q, digits, problem)
            out.append(TraceSample(s.alpha, float(p.q), float(p.eta_M), p.sign, complex(p.K)))
        except Exception:  # pragma: no cover - keep the float sample if the ball Newton fails
            out.append(s)
    return out
