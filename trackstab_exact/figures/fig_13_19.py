"""Instability lines of a moving mass: Figs. 6, 7 (track, κp = 0.8 and 8), 8 (real q_M against α,
κp = 8), 13–16 (Cases 1–4 at several damping levels), 17 (Case 1, 1e-4 and 1e-10: the sudden jump
of the critical velocity), 18–19 (Cases 3 and 4 at low damping, one panel per level).

Each figure: PNG + PDF, and a CSV of every branch sample (figure, damping, branch, α, q, ηM,
sign).  One colour per branch (a colour family per damping level where levels share an axes),
closed branches thick, the region near the critical velocities zoomed in an inset, and for
Fig. 19 the paper's mass ηM = 60 at damping 1e-6 with its unstable α-intervals shaded.  The
α- and ηM-windows are ours (the paper does not state them); the titles give the branch counts
next to the paper's where the paper states them (Figs. 18, 19; Sec. 5.4), and ``docs/errata.md``
says where our counts and the paper's differ.  The lines are cached (trackstab_exact.cache) —
delete ``.trackstab_cache`` to recompute.

``fast``: every figure in a narrowed α-window around its critical velocities, without the
1e-10 level and with coarser slices (well under a minute each).  A narrowed window holds fewer
branches, so fast titles never set their counts next to the paper's.
"""

from __future__ import annotations

import csv
import textwrap
from dataclasses import dataclass, replace
from pathlib import Path

from matplotlib.figure import Figure

from trackstab_exact import api as ts
from trackstab_exact.figures.output import save_figure
from trackstab_exact import plotting
from trackstab_exact.paper_values import CASE4_LIMIT, LOW_DAMPING_BRANCHES, TABLE3_PCV

__all__ = ["LinesFigure", "FIGURES", "FAST", "figure_spec", "compute_lines", "level_intervals",
           "draw", "PROVIDES", "DESCRIPTIONS", "make"]

TRACK = ts.TrackParams.preset("track")
TRACK_DAMPINGS = (None, "1e-4", "1e-5", "1e-6")  # None: the track's own damping


@dataclass(frozen=True, kw_only=True)
class LinesFigure:
    """The settings of one instability-line figure (one source for ``make`` and the notebooks);
    every field is given by name.

    ``levels`` are damping values (None: the parameter set's own damping); ``window`` the
    α-window, ``top`` the ηM top, ``step`` the slice spacing; ``panels``: one panel per level
    (else all levels on one axes); ``qm``: a second panel with the real q_M; ``inset``: the
    zoomed region (α_lo, α_hi[, ηM_lo, ηM_hi]); ``level``: (damping, ηM) of a mass whose unstable
    α-intervals are shaded; ``paper``: the paper's (branches, closed) per damping level, where
    it states them; ``fast``: the narrowed settings of a quick run.
    """

    name: str
    title: str
    case: str
    params: ts.TrackParams
    levels: tuple
    window: tuple
    top: float
    step: str
    log: bool = True
    panels: bool = False
    qm: bool = False
    inset: tuple | None = None
    level: tuple | None = None
    paper: dict | None = None
    fast: bool = False

    @property
    def number(self) -> int:
        return int(self.name.removeprefix("fig_"))

    def damped(self, eta) -> ts.TrackParams:
        """The parameter set at damping level ``eta`` (None: its own damping)."""
        return self.params if eta is None else self.params.with_damping(eta)

    def paper_counts(self, eta):
        """The paper's (branches, closed) at ``eta`` — None in fast mode (a narrowed window) or
        where the paper states no count."""
        if self.fast or not self.paper:
            return None
        return self.paper.get(eta)


def _case(name):
    return ts.TrackParams.preset(name)


_LOW = {"case3": LOW_DAMPING_BRANCHES["case3"], "case4": LOW_DAMPING_BRANCHES["case4"]}

FIGURES = {f.name: f for f in (
    LinesFigure(name="fig_06", title="track (Sec. 5.2), κp = 0.8", case="track", params=TRACK,
                levels=TRACK_DAMPINGS, window=("0.3", "2.0"), top=1e3, step="0.01", log=False,
                inset=("0.97", "1.1", "0", "300")),
    LinesFigure(name="fig_07", title="track (Sec. 5.2), κp = 8", case="track", params=TRACK.with_(kappa_p=8),
                levels=TRACK_DAMPINGS, window=("0.3", "2.5"), top=1e3, step="0.01", inset=("1.0", "1.6")),
    LinesFigure(name="fig_08", title="track with κp = 8 (Sec. 5.2), with the real mass-induced frequencies q_M",
                case="track", params=TRACK.with_(kappa_p=8), levels=TRACK_DAMPINGS, window=("0.3", "2.5"),
                top=1e3, step="0.01", qm=True),
    LinesFigure(name="fig_13", title="Case 1 of Table 3", case="case1", params=_case("case1"),
                levels=("0.1", "0.05", "1e-4", "1e-10"), window=("0.1", "5.0"), top=1e3, step="0.01", qm=True),
    LinesFigure(name="fig_14", title="Case 2 of Table 3", case="case2", params=_case("case2"),
                levels=("0.1", "0.05", "1e-4", "1e-10"), window=("0.1", "3.0"), top=1e3, step="0.01", qm=True),
    LinesFigure(name="fig_15", title="Case 3 of Table 3", case="case3", params=_case("case3"),
                levels=("0.1", "0.05", "0.01", "1e-4", "1e-10"), window=("0.3", "0.74"), top=1e3, step="0.005",
                inset=("0.43", "0.5")),
    LinesFigure(name="fig_16", title="Case 4 of Table 3", case="case4", params=_case("case4"),
                levels=("0.1", "0.05", "0.01", "1e-4", "1e-10"), window=("0.25", "0.6"), top=1e3, step="0.005",
                inset=("0.43", "0.475")),
    LinesFigure(name="fig_17", title="Case 1 at low damping: the sudden jump of the critical velocity",
                case="case1", params=_case("case1"), levels=("1e-4", "1e-10"), window=("0.14", "0.63"), top=1e5,
                step="0.005", panels=True, inset=("0.145", "0.165")),
    LinesFigure(name="fig_18", title="Case 3 at low damping", case="case3", params=_case("case3"),
                levels=("1e-4", "1e-5", "1e-10"), window=("0.25", "0.8"), top=1e4, step="0.005", panels=True,
                inset=("0.43", "0.5"), paper=_LOW["case3"]),
    LinesFigure(name="fig_19", title="Case 4 at low damping", case="case4", params=_case("case4"),
                levels=("1e-4", "1e-6", "1e-10"), window=("0.25", "0.8"), top=1e4, step="0.005", panels=True,
                inset=("0.43", "0.475"), level=("1e-6", CASE4_LIMIT["eta_M"]), paper=_LOW["case4"]),
)}

#: narrowed settings for ``fast=True`` (no 1e-10 level, a window around the critical velocities)
FAST = {
    "fig_06": replace(FIGURES["fig_06"], levels=(None, "1e-4"), window=("0.85", "1.3"), step="0.02",
                      inset=("0.95", "1.05"), fast=True),
    "fig_07": replace(FIGURES["fig_07"], levels=(None, "1e-4"), window=("0.9", "1.6"), step="0.02",
                      inset=None, fast=True),
    "fig_08": replace(FIGURES["fig_08"], levels=(None, "1e-4"), window=("0.9", "1.6"), step="0.02", fast=True),
    "fig_13": replace(FIGURES["fig_13"], levels=("0.1", "1e-4"), window=("0.5", "1.0"), step="0.02", fast=True),
    "fig_14": replace(FIGURES["fig_14"], levels=("0.1", "1e-4"), window=("2.0", "3.0"), step="0.04", fast=True),
    "fig_15": replace(FIGURES["fig_15"], levels=("0.1", "0.01"), window=("0.43", "0.5"), step="0.005",
                      inset=None, fast=True),
    "fig_16": replace(FIGURES["fig_16"], levels=("0.1", "0.01"), window=("0.43", "0.48"), step="0.005",
                      inset=None, fast=True),
    "fig_17": replace(FIGURES["fig_17"], levels=("1e-4",), window=("0.14", "0.16"), step="0.005",
                      inset=None, fast=True),
    "fig_18": replace(FIGURES["fig_18"], levels=("1e-4",), window=("0.44", "0.48"), step="0.005",
                      inset=None, fast=True),
    "fig_19": replace(FIGURES["fig_19"], levels=("1e-4", "1e-6"), window=("0.43", "0.48"), step="0.005",
                      inset=None, fast=True),
}

PROVIDES = tuple(FIGURES[n].number for n in FIGURES)

DESCRIPTIONS = {
    6: "Fig. 6: instability lines (α–ηM) of the track, κp = 0.8, at its own damping and 1e-4, 1e-5, 1e-6",
    7: "Fig. 7: instability lines of the track with κp = 8 at its own damping and 1e-4, 1e-5, 1e-6",
    8: "Fig. 8: real mass-induced frequencies q_M on the instability lines of the track, κp = 8",
    13: "Fig. 13: instability lines and real q_M of Case 1 at damping 0.1, 0.05, 1e-4, 1e-10",
    14: "Fig. 14: instability lines and real q_M of Case 2 at damping 0.1, 0.05, 1e-4, 1e-10",
    15: "Fig. 15: instability lines of Case 3 at damping 0.1, 0.05, 0.01, 1e-4, 1e-10",
    16: "Fig. 16: instability lines of Case 4 at damping 0.1, 0.05, 0.01, 1e-4, 1e-10",
    17: "Fig. 17: Case 1 at damping 1e-4 and 1e-10 — the sudden jump of the critical velocity",
    18: "Fig. 18: Case 3 at damping 1e-4, 1e-5, 1e-10, one panel per level, branch counts vs the paper",
    19: "Fig. 19: Case 4 at damping 1e-4, 1e-6, 1e-10, with the unstable α-intervals of ηM = 60",
}

PCV = {"case2": [TABLE3_PCV["case2"]["PCV1"], TABLE3_PCV["case2"]["PCV2"]],
       "case3": [TABLE3_PCV["case3"]["PCV1"]], "case4": []}


def figure_spec(fig, fast: bool = False) -> LinesFigure:
    """The settings of figure ``fig`` (17, "17" or "fig_17"); the narrowed ones if ``fast``.

    >>> figure_spec(19).levels
    ('1e-4', '1e-6', '1e-10')
    >>> figure_spec("19", fast=True).paper_counts("1e-6") is None   # never compared in fast mode
    True
    """
    s = str(fig).strip().lower().removeprefix("fig").removeprefix("_").removeprefix(".")
    name = f"fig_{int(s):02d}" if s.isdigit() else f"fig_{s}"
    if name not in FIGURES:
        raise ValueError(f"no instability-line figure {fig!r}; these are {', '.join(map(str, PROVIDES))}")
    return FAST[name] if fast else FIGURES[name]


def compute_lines(spec: LinesFigure, *, progress: bool = False) -> list:
    """The instability lines of every damping level of ``spec`` (cached)."""
    return [ts.cached_call(ts.instability_lines, spec.damped(eta), spec.window, spec.top, slice_step=spec.step,
                        progress=progress) for eta in spec.levels]


def level_intervals(spec: LinesFigure, *, progress: bool = False):
    """The unstable α-intervals of the mass ``spec.level`` = (damping, ηM) in the window (cached),
    or None when the figure draws no level."""
    if spec.level is None:
        return None
    eta, eta_M = spec.level
    return ts.cached_call(ts.unstable_intervals, spec.damped(eta), eta_M, spec.window, digits=20,
                       slice_step=spec.step, progress=progress)


def _count_title(spec, eta, L) -> str:
    n, nc = L.n_branches, L.n_closed
    ours = f"{n} branch{'es' if n != 1 else ''}, {'none' if nc == 0 else nc} closed"
    stalled = sum(1 for b in L.branches if "stalled" in b.ends)
    if stalled:
        ours += f", {stalled} with unresolved (stalled) ends"
    paper = spec.paper_counts(eta)
    if paper is not None:
        return f"{ours}; the paper: {paper[0]}, {'none' if paper[1] == 0 else paper[1]} closed"
    if spec.fast:
        return f"{ours} in the narrowed window"
    return ours


def _suptitle(spec: LinesFigure) -> str:
    lo, hi = spec.window
    win = f"α ∈ [{lo}, {hi}], ηM ≤ {spec.top:g}"
    mode = "\nfast mode: a narrowed window, so the branch counts are not comparable with the paper's" \
        if spec.fast else ""
    return f"Fig. {spec.number}: instability lines of the moving mass, {spec.title}\n({win}){mode}"


def draw(spec: LinesFigure, lines, resonances=None, intervals=None):
    """The matplotlib figure of ``spec`` from its computed ``lines`` (one per damping level).

    A :class:`matplotlib.figure.Figure` not registered with pyplot (nothing to close; it
    displays in a notebook and saves with ``savefig``).

    ``resonances``: the moving-force CV/FCV (default: :func:`critical_velocities` of the
    undamped case); ``intervals``: an :class:`UnstableIntervals` for ``spec.level`` (default:
    :func:`level_intervals`).
    """
    if resonances is None:
        resonances = ts.critical_velocities(spec.params.undamped_copy(), digits=15)
    if intervals is None and spec.level is not None:
        intervals = level_intervals(spec)
    pcv = PCV.get(spec.case, [])
    kw = dict(pcv=pcv, log=spec.log, alpha_range=spec.window, eta_M_max=spec.top)
    if spec.panels:
        fig = Figure(figsize=(6.2 * len(lines), 7.0), layout="constrained")
        axs = fig.subplots(1, len(lines), squeeze=False)
        for ax, eta, L in zip(axs[0], spec.levels, lines):
            show = spec.level is not None and spec.level[0] == eta
            plotting.plot_instability_lines(
                L, resonances, ax=ax, inset=spec.inset, intervals=intervals if show else None,
                title=f"{plotting.damping_label(L.params)}\n{_count_title(spec, eta, L)}", **kw)
    elif spec.qm:
        fig = Figure(figsize=(13, 6.2), layout="constrained")
        axs = fig.subplots(1, 2)
        plotting.plot_instability_lines(lines, resonances, ax=axs[0], inset=spec.inset,
                                        title="instability lines", **kw)
        plotting.plot_qm(lines, resonances, pcv=pcv, ax=axs[1], alpha_range=spec.window,
                         title="real mass-induced frequency on the lines")
    else:
        fig = Figure(figsize=(8.5, 6.6), layout="constrained")
        ax = fig.subplots()
        plotting.plot_instability_lines(lines, resonances, ax=ax, inset=spec.inset, **kw)
    chars = int(fig.get_size_inches()[0] * 72 / (10 * 0.55))
    fig.suptitle("\n".join(textwrap.fill(t, chars) for t in _suptitle(spec).split("\n")), fontsize=10)
    return fig


def _write_csv(path, spec, lines):
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["figure", "damping", "branch", "alpha", "q", "eta_M", "sign_dImK_dq", "closed",
                    "start", "end"])
        for L in lines:
            d = "/".join(f"{float(x):g}" for x in L.params.damping)
            for i, b in enumerate(L.branches):
                for a, q, e, s in zip(b.alpha, b.q, b.eta_M, b.sign):
                    w.writerow([spec.name, d, i, f"{a:.15g}", f"{q:.15g}", f"{e:.15g}", int(s), b.closed,
                                b.ends[0], b.ends[1]])


def make(outdir: Path, fast: bool, only=None) -> list[Path]:
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    out = []
    for name in FIGURES:
        if only and name not in only:
            continue
        spec = figure_spec(name, fast)
        lines = compute_lines(spec)
        out += save_figure(draw(spec, lines), outdir, name)
        p = outdir / f"{name}.csv"
        _write_csv(p, spec, lines)
        out.append(p)
    return out


if __name__ == "__main__":  # pragma: no cover
    import argparse

    ap = argparse.ArgumentParser()
    ap.add_argument("outdir", nargs="?", default="figures")
    ap.add_argument("--fast", action="store_true")
    a = ap.parse_args()
    for p in make(Path(a.outdir), a.fast):
        print(p)
