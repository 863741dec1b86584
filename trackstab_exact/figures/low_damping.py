"""The low-damping studies of Sec. 5.4 (Figs. 17–19): the one helper the three notebooks call.

:func:`low_damping_study` returns a :class:`LowDampingStudy` for figure 17, 18 or 19.  Its
settings are those of :mod:`trackstab_exact.figures.fig_13_19` (the same figure ``make
figures`` draws), and each step is a method that computes (through the result cache) and
returns a printable result:

* :meth:`LowDampingStudy.resonances` — the exact moving-force CV/FCV (Sec. 3.3);
* :meth:`LowDampingStudy.lines` / :meth:`~LowDampingStudy.figure` — the instability lines
  per damping level and the figure;
* :meth:`LowDampingStudy.counts` — branches and closed branches, next to the paper's only for
  the paper's full window (never in fast mode, whose window is narrowed);
* :meth:`LowDampingStudy.closing_above` — which open branches close when the ηM cap is raised
  (a loop whose top lies above the window is open in the window);
* :meth:`LowDampingStudy.critical_velocities`, :meth:`~LowDampingStudy.intervals` and
  :meth:`~LowDampingStudy.paper_limit` — the critical velocity of the moving mass, every
  unstable α-interval, and the paper's stability limit against ours (Sec. 5.5).

Only the package's public API is used.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from fractions import Fraction

import mpmath

from trackstab_exact import api as ts
from trackstab_exact.figures import fig_13_19
from trackstab_exact.paper_values import CASE3_STABILITY, CASE4_LIMIT
from trackstab_exact.results import TableMixin

__all__ = ["LowDampingStudy", "StudyTable", "CriticalVelocityChecks", "PaperLimit", "low_damping_study"]

#: the full α-range of the critical-velocity search (the paper's Sec. 5.5 search)
CV_RANGE = ("0.05", "5")

#: digits of the interval ends (20: the paper's 15-digit limit can be seen to be truncated or rounded)
INTERVAL_DIGITS = 20

@dataclass(frozen=True)
class CriticalVelocityChecks:
    """The (damping, ηM) pairs at which a study computes the critical velocity of the moving mass:
    every level of ``dampings`` with every ``eta_M``; in fast mode the subsets ``fast_*``."""

    dampings: tuple
    eta_M: tuple
    fast_dampings: tuple
    fast_eta_M: tuple


@dataclass(frozen=True)
class PaperLimit:
    """A stability limit the paper states (Sec. 5.5): at ``damping`` and ``eta_M`` the motion is
    stable at α = ``stable`` and unstable at ``unstable``; ``alpha``: the limit the paper prints
    (None where it gives only the bracket)."""

    damping: str
    eta_M: object
    stable: object
    unstable: object
    alpha: str | None = None

    @classmethod
    def from_paper(cls, damping: str, values: dict) -> "PaperLimit":
        """From an entry of :mod:`trackstab_exact.paper_values` (keys eta_M, stable, unstable[, alpha])."""
        return cls(damping, values["eta_M"], values["stable"], values["unstable"], values.get("alpha"))


#: per figure: damping levels of the critical-velocity checks, their ηM, and the fast subset
CHECKS = {
    17: CriticalVelocityChecks(dampings=("1e-4", "1e-10"), eta_M=(60, 600, 6000), fast_dampings=("1e-4",),
                               fast_eta_M=(6000,)),
    18: CriticalVelocityChecks(dampings=("0.01",), eta_M=(60, 600, 6000), fast_dampings=("0.01",), fast_eta_M=(60,)),
    19: CriticalVelocityChecks(dampings=("1e-6",), eta_M=(60, 600, 6000), fast_dampings=("1e-6",), fast_eta_M=(60,)),
}

#: the paper's stability limits (Sec. 5.5) that a study can set next to ours
PAPER_LIMITS = {18: PaperLimit.from_paper("0.01", CASE3_STABILITY),
                19: PaperLimit.from_paper("1e-6", CASE4_LIMIT)}


@dataclass(frozen=True)
class StudyTable(TableMixin):
    """A small printable table of a study step: a title, rows (dicts) and notes in words."""

    title: str
    rows: tuple
    notes: tuple = ()

    def table_rows(self):
        return [dict(r) for r in self.rows]

    def __str__(self):
        text = ts.format_table(self.table_rows(), self.title)
        return "\n".join([text, *self.notes])

    def __len__(self):
        return len(self.rows)


def _mp(x):
    if isinstance(x, Fraction):
        return mpmath.mpf(x.numerator) / x.denominator
    return mpmath.mpf(x)


def _fmt(x, digits=15) -> str:
    if isinstance(x, Fraction):
        return str(float(x)) if x.denominator != 1 else str(x.numerator)
    return mpmath.nstr(x, digits)


@dataclass
class LowDampingStudy:
    """One of the paper's low-damping figures (17, 18, 19) step by step; see the module doc."""

    figure_number: int
    fast: bool = False
    spec: fig_13_19.LinesFigure = field(init=False)

    def __post_init__(self):
        if self.figure_number not in CHECKS:
            raise ValueError(f"low-damping studies exist for figures {sorted(CHECKS)}, not {self.figure_number!r}")
        self.spec = fig_13_19.figure_spec(self.figure_number, fast=self.fast)

    # ------------------------------------------------------------------ settings
    @property
    def params(self) -> ts.TrackParams:
        return self.spec.params

    @property
    def cv_range(self) -> tuple:
        """The α-range of the critical-velocity search: the paper's (0.05, 5), or the narrowed
        window in fast mode."""
        return self.spec.window if self.fast else CV_RANGE

    @property
    def check_dampings(self) -> tuple:
        c = CHECKS[self.figure_number]
        return c.fast_dampings if self.fast else c.dampings

    @property
    def check_eta_M(self) -> tuple:
        c = CHECKS[self.figure_number]
        return c.fast_eta_M if self.fast else c.eta_M

    def settings(self) -> StudyTable:
        """What is computed: the case, damping levels, windows and the mode."""
        s = self.spec
        rows = ({"setting": "parameters", "value": str(s.params)},
                {"setting": "damping levels (ηp = ηb = ηf)", "value": ", ".join(map(str, s.levels))},
                {"setting": "α-window of the lines", "value": f"[{s.window[0]}, {s.window[1]}]"},
                {"setting": "ηM window", "value": f"0 < ηM ≤ {s.top:g}"},
                {"setting": "slice spacing", "value": s.step},
                {"setting": "critical-velocity search", "value": f"α ∈ [{self.cv_range[0]}, {self.cv_range[1]}]"})
        notes = (("FAST mode: a narrowed window and fewer levels — a quick check that the notebook runs; "
                  "its counts are not the paper's and are not compared with them."),) if self.fast else ()
        return StudyTable(f"Fig. {self.figure_number} — {s.title}", rows, notes)

    # ------------------------------------------------------------------ steps
    @functools.cached_property
    def _resonances(self):
        return ts.critical_velocities(self.params.undamped_copy(), digits=20)

    def resonances(self):
        """The exact moving-force critical velocities of the undamped case (Sec. 3.3)."""
        return self._resonances

    @functools.cached_property
    def _lines(self):
        return dict(zip(self.spec.levels, fig_13_19.compute_lines(self.spec)))

    def lines(self) -> dict:
        """Damping level → :class:`InstabilityLines` in the figure's window."""
        return self._lines

    @functools.cached_property
    def _level_intervals(self):
        return fig_13_19.level_intervals(self.spec)

    def figure(self):
        """The figure (one panel per damping level), as ``make figures`` draws it."""
        return fig_13_19.draw(self.spec, list(self._lines.values()), self._resonances, self._level_intervals)

    def counts(self) -> StudyTable:
        """Branches and closed branches per level; the paper's counts only for the full window."""
        rows = []
        for eta, L in self._lines.items():
            row = {"damping": eta, "branches": L.n_branches, "closed": L.n_closed,
                   "with stalled ends": sum(1 for b in L.branches if "stalled" in b.ends)}
            paper = self.spec.paper_counts(eta)
            if not self.fast:
                row["paper: branches"] = paper[0] if paper else "not stated"
                row["paper: closed"] = paper[1] if paper else "not stated"
            rows.append(row)
        lo, hi = self.spec.window
        title = f"Branches in α ∈ [{lo}, {hi}], ηM ≤ {self.spec.top:g}"
        notes = ["FAST mode: the window is narrowed, so these counts are not comparable with the paper's "
                 "(not compared)."] if self.fast else []
        if any(r["with stalled ends"] for r in rows):
            notes.append("A stalled end is a piece of the curve the continuation could not resolve: such a "
                         "count is not complete.")
        return StudyTable(title, tuple(rows), tuple(notes))

    def closing_above(self, factor: float = 100) -> StudyTable:
        """Re-trace with the ηM cap raised ``factor``-fold: the branches that close there are loops
        whose top lies above the figure's window (open in it).  Runs for the levels whose count
        the paper states (in fast mode: the last level, in the narrowed window)."""
        if self.fast:
            levels = self.spec.levels[-1:]
        else:
            levels = tuple(eta for eta in self.spec.levels if self.spec.paper and eta in self.spec.paper)
        rows = []
        top = self.spec.top * float(factor)
        for eta in levels:
            L = self._lines[eta]
            hi = ts.cached_call(ts.instability_lines, self.spec.damped(eta), self.spec.window, top,
                             slice_step=self.spec.step, progress=False)
            new = [b for b in hi.branches if b.closed]
            rows.append({"damping": eta, f"branches (ηM ≤ {self.spec.top:g})": L.n_branches,
                         f"closed (ηM ≤ {self.spec.top:g})": L.n_closed,
                         f"branches (ηM ≤ {top:g})": hi.n_branches, f"closed (ηM ≤ {top:g})": hi.n_closed,
                         "closed loops (α-range, top ηM)": "; ".join(
                             f"[{b.alpha_min:.5f}, {b.alpha_max:.5f}] up to {float(b.eta_M.max()):.3g}"
                             for b in new) or "none"})
        notes = () if rows else ("The paper states no branch count for this figure.",)
        return StudyTable(f"Open branches that close above the window (cap raised {factor:g}×)", tuple(rows),
                          notes)

    def critical_velocities(self, digits: int = 15) -> StudyTable:
        """The critical velocity of the moving mass (lowest unstable α in :attr:`cv_range`) for each
        checked damping level and ηM; a failure is shown with its message, never hidden."""
        rows = []
        for eta in self.check_dampings:
            for eM in self.check_eta_M:
                row = {"damping": eta, "ηM": eM}
                try:
                    cv = ts.cached_call(ts.mass_critical_velocity, self.spec.damped(eta), eM, self.cv_range,
                                     digits=digits)
                    row.update({"critical α": _fmt(cv.alpha, digits), "proven error": f"{cv.alpha_err:.1e}",
                                "q_M": _fmt(cv.q, digits), "unstable roots above": cv.unstable_components,
                                "note": "" if cv.complete else "incomplete below (see completeness)"})
                except (ValueError, ts.IncompleteResultError) as err:  # stable, refused or incomplete: say which
                    row.update({"critical α": "none", "proven error": "", "q_M": "", "unstable roots above": "",
                                "note": str(err)})
                rows.append(row)
        lo, hi = self.cv_range
        return StudyTable(f"Critical velocity of the moving mass in α ∈ [{lo}, {hi}] ({digits} digits)",
                          tuple(rows))

    @functools.cached_property
    def _intervals(self):
        eta, eM = self.check_dampings[0], self.check_eta_M[0]
        return ts.cached_call(ts.unstable_intervals, self.spec.damped(eta), eM, self.cv_range, digits=INTERVAL_DIGITS,
                           slice_step=self.spec.step, progress=False)

    def intervals(self):
        """Every unstable α-interval of the first checked (damping, ηM) in :attr:`cv_range`
        (ends to :data:`INTERVAL_DIGITS` digits)."""
        return self._intervals

    def paper_limit(self) -> StudyTable:
        """The paper's stability limit (Sec. 5.5) against the start of our unstable interval that
        contains it — for any search range that holds the paper's α (checked, not assumed)."""
        ref = PAPER_LIMITS.get(self.figure_number)
        if ref is None:
            return StudyTable("The paper's stability limit", (), ("The paper states no limit for this case.",))
        lo, hi = (Fraction(x) for x in self.cv_range)
        if not lo < ref.stable < ref.unstable < hi:
            return StudyTable("The paper's stability limit", (),
                              (f"The paper's limit lies outside the searched range [{lo}, {hi}].",))
        iv = ts.cached_call(ts.unstable_intervals, self.spec.damped(ref.damping), ref.eta_M, self.cv_range,
                            digits=INTERVAL_DIGITS, slice_step=self.spec.step, progress=False)
        stable, unstable = _mp(ref.stable), _mp(ref.unstable)
        starts = [x for x in iv.intervals if stable <= _mp(x.alpha_lo) <= unstable]
        paper = ref.alpha or f"between {_fmt(ref.stable)} (stable) and {_fmt(ref.unstable)} (unstable)"
        ours = _fmt(starts[0].alpha_lo, 20) if starts else "no interval starts there"
        below = [x for x in iv.intervals if _mp(x.alpha_hi) <= stable]
        notes = []
        if below:
            notes.append(f"{len(below)} unstable interval(s) lie below the paper's limit (first: "
                         f"[{_fmt(below[0].alpha_lo)}, {_fmt(below[0].alpha_hi)}]); see docs/errata.md.")
        agree = _agrees_with_paper(ref, starts[0].alpha_lo) if starts else False
        row = {"damping": ref.damping, "ηM": ref.eta_M, "the paper": paper,
               "ours (20 digits): start of the unstable interval": ours, "agree": "yes" if agree else "NO"}
        return StudyTable("The paper's stability limit (Sec. 5.5) and ours", (row,), tuple(notes))


def _agrees_with_paper(ref: PaperLimit, alpha) -> bool:
    """Our limit ``alpha`` against the paper's printed 15 digits: agreement when they are ours,
    truncated or rounded (a bracket without a printed α: the interval starting in it agrees)."""
    if not ref.alpha:
        return True
    return _fmt(alpha, 20)[:len(ref.alpha)] == ref.alpha or _fmt(alpha, 15) == ref.alpha


def low_damping_study(fig, *, fast: bool = False) -> LowDampingStudy:
    """The study behind notebook ``fig17_*``, ``fig18_*`` or ``fig19_*`` (``fig`` = 17, 18, 19).

    >>> s = low_damping_study(19, fast=True)
    >>> s.spec.levels, s.cv_range
    (('1e-4', '1e-6'), ('0.43', '0.48'))
    >>> "are not compared with them" in str(s.settings())   # fast mode says so
    True
    """
    return LowDampingStudy(int(str(fig).lower().removeprefix("fig").removeprefix("_")), fast=bool(fast))
