"""Fig. 22: time series of the beam at the moving point, Case 4 (η = 1e-6, ηM = 60) at
α = 0.4517 (stable) and 0.4518 (unstable; the exact limit is 0.451710491628607) — Sec. 5.5.

Green's-function method with κc = 375 (soft) and 23,563 (strong) against the semi-analytical
series (SAM): the stronger the contact, the closer the two methods.  (The paper's caption
prints α = 0.4157/0.4158; the text and the limit say 0.4517/0.4518.)  Writes
``fig_22.png/.pdf``, ``fig_22.csv`` (τ = 0, 5, …, 5000) and ``fig_22_growth.csv``.
``fast``: τ ≤ 1000.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from trackstab_exact import api as ts  # noqa: E402
from trackstab_exact import plotting  # noqa: E402

from trackstab_exact.paper_values import CASE4_LIMIT, FIG21, FIG22  # noqa: E402


PROVIDES = (22,)


def make(outdir: Path, fast: bool) -> list[Path]:
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    P = ts.TrackParams.preset("case4").with_damping(CASE4_LIMIT["damping"])
    eM = CASE4_LIMIT["eta_M"]
    T = 1000.0 if fast else 5000.0
    taus = np.arange(0.0, T + 1e-9, 5.0)
    dt = float(FIG21["dtau_green"])
    n = int(np.ceil(T / dt - 1e-9))
    fig, axs = plt.subplots(2, 1, figsize=(9, 6.5), layout="constrained")
    cols = {"tau": taus}
    growth_rows = []
    for ax, a, tag in zip(axs, FIG22["alphas"], "ab"):
        sam = ts.sam_time_series(P, a, eM, taus, FIG21["a"], FIG21["q_max"], FIG21["dq"])
        kernel = ts.green_kernel(P, a, dt, n, with_g=False)
        runs = [ts.green_time_series(P, a, eM, kc, T, dt, kernel=kernel) for kc in FIG22["kappa_c"]]
        rms = [float(np.sqrt(np.mean((r.at(taus) - sam) ** 2)) / np.sqrt(np.mean(sam ** 2))) for r in runs]
        d = ts.d_decomposition(P, a, eM)
        g = ts.contact_growth_rates(P, a, eM, FIG22["kappa_c"], q0=d.closest_q)
        for row in g.table_rows():
            growth_rows.append({"alpha": a, **row})
        plotting.plot_green_series(runs, ax, every=4,
                                   labels=[f"GFM soft κc = {FIG22['kappa_c'][0]} (RMS diff {100 * rms[0]:.3g} %)",
                                           f"GFM strong κc = {FIG22['kappa_c'][1]} (RMS diff {100 * rms[1]:.3g} %)"],
                                   sam=(taus, sam),
                                   title=f"({tag}) α = {a}: {'stable' if d.stable else 'unstable'}, "
                                         f"rigid growth rate {-g.rigid_root.imag:.3g}")
        cols[f"SAM_{a}"] = sam
        for kc, r in zip(FIG22["kappa_c"], runs):
            cols[f"GFM_{a}_kc_{kc}"] = r.at(taus)
    fig.suptitle("Fig. 22 — Case 4, ηp = ηb = ηf = 1e-6, ηM = 60", fontsize=10)
    written = []
    for ext in (".png", ".pdf"):
        path = outdir / f"fig_22{ext}"
        fig.savefig(path, dpi=150)
        written.append(path)
    plt.close(fig)
    path = outdir / "fig_22.csv"
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(list(cols))
        for i in range(taus.size):
            w.writerow([f"{cols[c][i]:.12g}" for c in cols])
    written.append(path)
    path = outdir / "fig_22_growth.csv"
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(growth_rows[0]))
        w.writeheader()
        w.writerows(growth_rows)
    written.append(path)
    return written
