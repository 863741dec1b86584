"""Figs. 9–12: steady-state parametric analysis of the Table 3 cases (undamped, radiation limit).

For each case: max/min of w̃ over the whole beam and w̃ at the active point (AP) against α,
in the paper's α-scales (panels a–c), with the exact CVs/FCVs (resonance module) and the
PCVs located by :func:`trackstab_exact.pseudocritical_velocities`.  Writes
``fig_<09..12>_case<k>.png/.pdf``, the sweep (``…_sweep.csv``) and the CV/FCV/PCV table with
the α of every extreme (``…_pcv.csv``).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from trackstab_exact import api as ts  # noqa: E402
from trackstab_exact import plotting  # noqa: E402

# (figure number, case, α-scales of the panels, α-step of the PCV search)
FIGS = [
    (9, "case1", [(0.12, 0.18), (0.5, 1.0), (3.5, 5.0)], 1e-3),
    (10, "case2", [(0.1, 0.2), (0.45, 0.75), (1.5, 3.0)], 1e-3),
    (11, "case3", [(0.3, 0.5), (0.6, 0.8)], 1e-3),
    (12, "case4", [(0.25, 0.36), (0.42, 0.47)], 1e-4),
]


PROVIDES = (9, 10, 11, 12)

DESCRIPTIONS = {n: f"Fig. {n}: steady-state parametric analysis of {case.replace('case', 'Case ')} (undamped): max/min "
                   f"deflection and the active point against α, with CV/FCV and PCV" for n, case, _, _ in FIGS}


def make(outdir: Path, fast: bool, only=None) -> list[Path]:
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    for num, case, scales, pstep in FIGS:
        if only and f"fig_{num:02d}" not in only:
            continue
        P = ts.TrackParams.preset(case)
        # the CV/FCV/PCV table (coarser in fast mode)
        step = 5 * pstep if fast else pstep
        lo = min(a for a, _ in scales)
        hi = max(b for _, b in scales)
        A = ts.pseudocritical_velocities(P, alpha_range=(lo, hi), step=step, refine=step / 10)
        # the plotted curves: a dense grid per panel
        npts = 200 if fast else 1500
        grid = np.unique(np.concatenate([np.linspace(a, b, npts) for a, b in scales]))
        res_alphas = [it.alpha for it in A if it.kind != "PCV"]
        grid = grid[np.min(np.abs(grid[:, None] - np.array(res_alphas)[None, :]), axis=1) > 1e-7] \
            if res_alphas else grid
        S = ts.parametric_sweep(P, grid, progress=False)
        fig, axes = plt.subplots(1, len(scales), figsize=(4.6 * len(scales), 3.8), layout="constrained")
        for ax, (a, b), letter in zip(np.atleast_1d(axes), scales, "abc"):
            plotting.plot_parametric(S, A, ax=ax, xlim=(a, b), title=f"({letter})")
        fig.suptitle(f"Fig. {num}: parametric analysis, {case}: {P} (undamped, radiation limit)", fontsize=9)
        stem = outdir / f"fig_{num:02d}_{case}"
        for ext in (".png", ".pdf"):
            fig.savefig(stem.with_suffix(ext), dpi=150)
            written.append(stem.with_suffix(ext))
        plt.close(fig)
        path = Path(f"{stem}_sweep.csv")
        S.to_csv(path)
        written.append(path)
        path = Path(f"{stem}_pcv.csv")
        A.to_csv(path)
        written.append(path)
    return written
