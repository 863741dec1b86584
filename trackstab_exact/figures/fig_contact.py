"""The critical velocity of the moving mass on a linear contact spring κc, against κc.

Cases 3 and 4 of Table 3 at damping 1e-4 and 1e-6 (ηp = ηb = ηf), ηM = 60: each point is a
certified :func:`~trackstab_exact.mass_critical_velocity` with ``kappa_c`` set
(:mod:`~trackstab_exact.instability.contact`), κc from 10 to 10⁶ on a log axis.  Top row:
α_cr(κc) with the rigid-contact value as a horizontal line (the limit κc → ∞); bottom row: the
deficit α_rigid − α_cr(κc) on log–log axes with a line of slope −1 — the deficit is first order
in 1/κc (a softer contact lowers the critical velocity by C/κc + O(1/κc²)).  A point whose search
is not complete (``complete`` False) is drawn as an open red marker, and a κc without a result
as a red tick on the κc axis: neither is hidden.

Writes ``contact_kappa_c.png/.pdf`` and the table of every point as ``contact_kappa_c.csv``.
``fast``: four κc values per track instead of sixteen.
"""

from __future__ import annotations

import math
import textwrap
import time
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import mpmath
import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import LogLocator, ScalarFormatter

from trackstab_exact import api as ts
from trackstab_exact.figures.output import save_figure
from trackstab_exact.errors import IncompleteResultError
from trackstab_exact.results import TableMixin

__all__ = ["ContactPoint", "ContactSweep", "ContactStudy", "KAPPA_C", "KAPPA_C_FAST", "TRACKS",
           "kappa_c_sweep", "contact_study", "draw", "PROVIDES", "DESCRIPTIONS", "make"]

#: κc of the full figure: 1, 2, 5 per decade from 10 to 10⁶ (exact values)
KAPPA_C = tuple(Fraction(m) * 10 ** e for e in range(1, 6) for m in (1, 2, 5)) + (Fraction(10) ** 6,)
#: κc of the fast figure
KAPPA_C_FAST = (Fraction(10), Fraction(100), Fraction(10) ** 4, Fraction(10) ** 6)
#: (preset, damping ηp = ηb = ηf) of the figure's columns
TRACKS = (("case3", "1e-4"), ("case3", "1e-6"), ("case4", "1e-4"), ("case4", "1e-6"))
#: the mass ratio of the figure (the paper's Sec. 5.5 mass)
ETA_M = 60

_INCOMPLETE = "crimson"


@dataclass(frozen=True)
class ContactPoint:
    """The mass critical velocity on one contact.

    Attributes
    ----------
    kappa_c : Fraction or None
        The contact-spring stiffness κc (None: the rigid contact).
    alpha : mpmath.mpf or None
        α_cr (None when the search gave no result; ``note`` says why).
    alpha_err : float
        The proven error bound of ``alpha`` (inf without a result).
    complete : bool
        The search below ``alpha`` rests on resolved traces only (False: drawn as incomplete).
    note : str
        Empty, or why the point is incomplete or missing.
    seconds : float
        Wall time of this point in this run (milliseconds when read from the cache).
    """

    kappa_c: Fraction | None
    alpha: object
    alpha_err: float
    complete: bool
    note: str = ""
    seconds: float = 0.0

    @property
    def found(self) -> bool:
        return self.alpha is not None


@dataclass(frozen=True)
class ContactSweep(TableMixin):
    """α_cr against κc on one track, with the rigid-contact value.

    Attributes
    ----------
    case : str
        The preset name (``"case3"``).
    damping : str
        ηp = ηb = ηf.
    eta_M : int or Fraction
    rigid : ContactPoint
        The rigid contact (κc → ∞).
    points : tuple of ContactPoint
        One per κc, increasing.
    """

    case: str
    damping: str
    eta_M: object
    rigid: ContactPoint
    points: tuple

    @property
    def label(self) -> str:
        return f"Case {self.case.removeprefix('case')}, ηp = ηb = ηf = {float(self.damping):g}"

    def deficit(self, point: ContactPoint):
        """α_rigid − α_cr(κc) (mpf), or None without both values."""
        if not (point.found and self.rigid.found):
            return None
        return self.rigid.alpha - point.alpha

    def deficit_err(self, point: ContactPoint) -> float:
        """The proven bound of the error of :meth:`deficit` (the two α bounds added)."""
        return point.alpha_err + self.rigid.alpha_err

    def resolved(self, point: ContactPoint) -> bool:
        """The deficit is positive beyond its error bound (so it has a place on a log axis)."""
        d = self.deficit(point)
        return d is not None and float(d) > self.deficit_err(point)

    def slope(self) -> float:
        """The least-squares slope of log(deficit) against log κc over the complete, resolved
        points (−1 for a deficit first order in 1/κc); nan with fewer than two."""
        pts = [p for p in self.points if p.complete and self.resolved(p)]
        if len(pts) < 2:
            return math.nan
        x = np.log([float(p.kappa_c) for p in pts])
        y = np.log([float(self.deficit(p)) for p in pts])
        return float(np.polyfit(x, y, 1)[0])

    def coefficient(self) -> float:
        """κc·(α_rigid − α_cr) at the stiffest complete, resolved κc: the C of the first-order
        deficit C/κc (nan without such a point)."""
        pts = [p for p in self.points if p.complete and self.resolved(p)]
        if not pts:
            return math.nan
        p = max(pts, key=lambda p: p.kappa_c)
        return float(p.kappa_c) * float(self.deficit(p))

    def table_rows(self):
        rows = []
        for p in (self.rigid, *self.points):
            d = self.deficit(p) if p.kappa_c is not None else None
            rows.append({
                "case": self.case, "damping": self.damping, "eta_M": self.eta_M,
                "kappa_c": "rigid" if p.kappa_c is None else p.kappa_c,
                "alpha_cr": mpmath.nstr(p.alpha, 20) if p.found else "none",
                "alpha_err": p.alpha_err,
                "deficit": mpmath.nstr(d, 6) if d is not None else "",
                "kappa_c*deficit": (f"{float(p.kappa_c) * float(d):.6g}" if d is not None else ""),
                "complete": p.complete, "note": p.note, "seconds": round(p.seconds, 2)})
        return rows

    def __str__(self):
        return self._table_text(f"Mass critical velocity against κc: {self.label}, ηM = {self.eta_M}")


@dataclass(frozen=True)
class ContactStudy(TableMixin):
    """The sweeps of the figure (one per track) and how they were computed.

    Attributes
    ----------
    sweeps : tuple of ContactSweep
    kappa_c : tuple of Fraction
        The κc values of every sweep.
    fast : bool
    """

    sweeps: tuple
    kappa_c: tuple
    fast: bool = False

    table_title = "Mass critical velocity of ηM on a contact spring κc (deficit = α_rigid − α_cr)"

    @property
    def incomplete(self) -> list:
        """(sweep, point) of every point that is incomplete or has no result."""
        return [(s, p) for s in self.sweeps for p in (s.rigid, *s.points) if not (p.found and p.complete)]

    def table_rows(self):
        return [r for s in self.sweeps for r in s.table_rows()]

    def summary(self) -> str:
        """One line per track: the fitted slope and the first-order coefficient C."""
        return "\n".join(f"{s.label}: α_rigid = {mpmath.nstr(s.rigid.alpha, 15) if s.rigid.found else 'none'}, "
                         f"deficit ≈ C/κc with C = {s.coefficient():.6g}, log–log slope {s.slope():.4f}"
                         for s in self.sweeps)


def _exact(k) -> Fraction:
    """κc as an exact Fraction (a float by its shortest decimal: 94.25049 → 9425049/100000)."""
    return Fraction(repr(k)) if isinstance(k, float) else Fraction(k)


def _point(params, eta_M, kappa_c, *, executor, use_cache) -> ContactPoint:
    t0 = time.perf_counter()
    try:
        r = ts.cached_call(ts.mass_critical_velocity, params, eta_M, kappa_c=kappa_c, strict=False,
                           executor=executor, use_cache=use_cache)
    except (ValueError, IncompleteResultError) as err:  # stable, refused or not certified: say which
        return ContactPoint(kappa_c, None, math.inf, False, f"{type(err).__name__}: {err}",
                            time.perf_counter() - t0)
    note = "" if r.complete else "search incomplete below α_cr (see completeness)"
    return ContactPoint(kappa_c, r.alpha, float(r.alpha_err), bool(r.complete), note, time.perf_counter() - t0)


def kappa_c_sweep(case: str, damping: str, kappa_c=KAPPA_C, *, eta_M=ETA_M, executor=None,
                  use_cache: bool = True) -> ContactSweep:
    """α_cr of the mass ``eta_M`` on track ``case`` at damping ``damping`` for every κc, and rigid.

    Parameters
    ----------
    case : str
        A preset name (:meth:`TrackParams.preset`).
    damping : str
        ηp = ηb = ηf, exact (``"1e-4"``).
    kappa_c : sequence of numbers
        The contact-spring stiffnesses κc > 0 (sorted here).
    eta_M : number
    executor : see :func:`~trackstab_exact.mass_critical_velocity`
        Does not change the result.  The slice scans of one track are shared by its points
        within a process, so a sweep costs little more than its first point; with None the
        rigid point runs on the default process pool and the springs in this process.
    use_cache : bool
        Read and write :func:`~trackstab_exact.cached_call`'s cache.

    Returns
    -------
    ContactSweep
        Every point, certified or marked incomplete (never dropped).
    """
    P = ts.TrackParams.preset(case).with_damping(damping)
    rigid = _point(P, eta_M, None, executor=executor, use_cache=use_cache)
    # the rigid search has scanned (in this process) the slices the springs need: a process pool
    # per spring would cost more to start than the little left to compute
    later = "serial" if executor is None else executor
    ks = sorted(_exact(k) for k in kappa_c)
    pts = tuple(_point(P, eta_M, k, executor=later, use_cache=use_cache) for k in ks)
    return ContactSweep(case, str(damping), eta_M, rigid, pts)


def contact_study(fast: bool = False, *, tracks=TRACKS, kappa_c=None, eta_M=ETA_M, executor=None,
                  use_cache: bool = True) -> ContactStudy:
    """The sweeps of the figure: every track of ``tracks`` over ``kappa_c`` (default
    :data:`KAPPA_C`, or :data:`KAPPA_C_FAST` if ``fast``).

    >>> contact_study.__name__, len(KAPPA_C), float(KAPPA_C[0]), float(KAPPA_C[-1])
    ('contact_study', 16, 10.0, 1000000.0)
    """
    ks = tuple(kappa_c) if kappa_c is not None else (KAPPA_C_FAST if fast else KAPPA_C)
    sweeps = tuple(kappa_c_sweep(c, d, ks, eta_M=eta_M, executor=executor, use_cache=use_cache) for c, d in tracks)
    return ContactStudy(sweeps, tuple(sorted(_exact(k) for k in ks)), bool(fast))


def _plain_axis(ax):
    fmt = ScalarFormatter(useOffset=False)
    fmt.set_scientific(False)
    ax.yaxis.set_major_formatter(fmt)


def _draw_alpha(ax, s: ContactSweep, colour):
    xs = [float(p.kappa_c) for p in s.points]
    good = [p for p in s.points if p.found and p.complete]
    bad = [p for p in s.points if p.found and not p.complete]
    missing = [p for p in s.points if not p.found]
    if s.rigid.found:
        ax.axhline(float(s.rigid.alpha), color="k", lw=1.0, ls="--", zorder=1)
    if good:
        ax.plot([float(p.kappa_c) for p in good], [float(p.alpha) for p in good], "o-", color=colour, ms=4,
                lw=1.2, zorder=3)
    if bad:
        ax.plot([float(p.kappa_c) for p in bad], [float(p.alpha) for p in bad], "o", mfc="none", mec=_INCOMPLETE,
                mew=1.4, ms=8, zorder=4, gid="incomplete")
    for p in missing:
        ax.plot([float(p.kappa_c)], [0.0], marker="|", ms=14, mew=2, color=_INCOMPLETE, zorder=5, clip_on=False,
                transform=ax.get_xaxis_transform(), gid="missing")
    ax.set_xscale("log")
    ax.set_xlim(min(xs) / 1.6, max(xs) * 1.6)
    _plain_axis(ax)
    ax.tick_params(labelsize=7)
    ax.grid(True, which="major", lw=0.4, alpha=0.5)
    rigid = mpmath.nstr(s.rigid.alpha, 12) if s.rigid.found else "none (see the table)"
    ax.set_title(f"{s.label}\nα_rigid = {rigid}" + ("" if s.rigid.complete else " (incomplete)"), fontsize=8.5)


def _slope_triangle(ax, ks, C):
    """A slope −1 triangle (one decade each way) below the C/κc line, in the middle of the κc range."""
    lo, hi = math.log10(min(ks)), math.log10(max(ks))
    if hi - lo < 1.5:
        return
    x0 = 10 ** (0.5 * (lo + hi) - 0.5)
    x1 = 10 * x0
    y0 = C / x0 / 6  # the upper-left corner, below the line
    ax.plot([x0, x0, x1, x0], [y0, y0 / 10, y0 / 10, y0], color="0.35", lw=0.9, zorder=2, gid="slope-triangle")
    ax.text(x0 / 1.15, y0 / 10 ** 0.5, "1", fontsize=7.5, ha="right", va="center", color="0.25")
    ax.text(10 ** (math.log10(x0) + 0.5), y0 / 10 / 1.3, "1", fontsize=7.5, ha="center", va="top", color="0.25")


def _draw_deficit(ax, s: ContactSweep, colour):
    good = [p for p in s.points if p.complete and s.resolved(p)]
    bad = [p for p in s.points if p.found and s.rigid.found and s.resolved(p) and not (p.complete and s.rigid.complete)]
    if good:
        x = np.array([float(p.kappa_c) for p in good])
        ax.plot(x, [float(s.deficit(p)) for p in good], "o-", color=colour, ms=4, lw=1.2, zorder=3)
    if bad:
        ax.plot([float(p.kappa_c) for p in bad], [float(s.deficit(p)) for p in bad], "o", mfc="none",
                mec=_INCOMPLETE, mew=1.4, ms=8, zorder=4, gid="incomplete")
    C = s.coefficient()
    ks = np.array([float(p.kappa_c) for p in s.points])
    unresolved = [p for p in s.points if p.found and s.rigid.found and not s.resolved(p)]
    if unresolved:
        ax.text(0.96, 0.95, f"{len(unresolved)} deficit(s) within their error bound: not drawn",
                transform=ax.transAxes, fontsize=7, ha="right", va="top", color=_INCOMPLETE)
    if math.isfinite(C):
        ax.plot(ks, C / ks, color="k", lw=1.1, ls=":", zorder=5, gid="slope")
        _slope_triangle(ax, ks, C)
        slope = f"{s.slope():.3f}".replace("-", "−")
        ax.text(0.04, 0.05, f"fitted slope {slope}\nκc·deficit → C = {C:.4g}", transform=ax.transAxes,
                fontsize=7.5, va="bottom", ha="left",
                bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="0.7", alpha=0.9))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(min(ks) / 1.6, max(ks) * 1.6)
    ax.yaxis.set_major_locator(LogLocator(numticks=12))
    ax.tick_params(labelsize=7)
    ax.grid(True, which="major", lw=0.4, alpha=0.5)
    ax.set_xlabel("contact stiffness κc (log scale)", fontsize=8)


def draw(study: ContactStudy) -> Figure:
    """The figure of ``study``: one column per track, α_cr(κc) above, the deficit below.

    A :class:`matplotlib.figure.Figure` not registered with pyplot.  Incomplete points are open
    red circles (gid ``"incomplete"``), κc without a result red ticks on the κc axis (gid
    ``"missing"``); the C/κc line has gid ``"slope"``.
    """
    n = len(study.sweeps)
    width = max(3.6 * n + 0.6, 8.0)
    fig = Figure(figsize=(width, 7.4), layout="constrained")
    axs = fig.subplots(2, n, squeeze=False, sharex="col")
    colours = ("tab:blue", "tab:cyan", "tab:red", "tab:orange", "tab:green", "tab:purple")
    for j, s in enumerate(study.sweeps):
        c = colours[j % len(colours)]
        _draw_alpha(axs[0, j], s, c)
        _draw_deficit(axs[1, j], s, c)
    axs[0, 0].set_ylabel("critical velocity ratio α_cr", fontsize=8)
    axs[1, 0].set_ylabel("deficit α_rigid − α_cr (log scale)", fontsize=8)
    handles = [Line2D([], [], color="0.2", marker="o", ms=4, lw=1.2),
               Line2D([], [], color="k", ls="--", lw=1.0),
               Line2D([], [], color="k", lw=1.1, ls=":"),
               Line2D([], [], ls="none", marker="o", mfc="none", mec=_INCOMPLETE, mew=1.4, ms=8),
               Line2D([], [], ls="none", marker="|", ms=10, mew=2, color=_INCOMPLETE)]
    texts = ["certified α_cr (complete search)", "rigid contact (κc → ∞)",
             "C/κc (slope −1 on log–log axes): the deficit is first order in 1/κc",
             "incomplete search (not proven: no lower onset)", "no result at this κc (see the table)"]
    fig.legend(handles, texts, loc="outside lower center", ncol=3 if width > 12 else 2, fontsize=8, frameon=False)
    eta = study.sweeps[0].eta_M if study.sweeps else ETA_M
    mode = f"; fast: {len(study.kappa_c)} values of κc" if study.fast else ""
    n_bad = len(study.incomplete)
    flag = f"; {n_bad} point(s) incomplete or without a result, in red" if n_bad else "; every point complete"
    title = (f"Critical velocity of the moving mass ηM = {eta} on a contact spring κc (certified, "
             f"mass_critical_velocity){mode}{flag}\n"
             "a softer contact lowers α_cr: α_rigid − α_cr = C/κc + O(1/κc²), first order in 1/κc")
    chars = int(width * 72 / (10 * 0.55))
    fig.suptitle("\n".join(textwrap.fill(t, chars) for t in title.split("\n")), fontsize=10)
    return fig


PROVIDES = ("contact",)

DESCRIPTIONS = {"contact": "Mass critical velocity (ηM = 60) against the contact-spring stiffness κc, Cases 3 "
                           "and 4 at damping 1e-4 and 1e-6, with the rigid limit and the 1/κc deficit"}


def make(outdir: Path, fast: bool) -> list[Path]:
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    study = contact_study(fast)
    out = save_figure(draw(study), outdir, "contact_kappa_c")
    p = outdir / "contact_kappa_c.csv"
    study.to_csv(p)
    out.append(p)
    return out

