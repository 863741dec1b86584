"""Dispersion diagrams (Sec. 3.4) of the track preset (Sec. 5.2) and the four Table 3 cases.

For each preset: ϖ_k(p) with the tangent lines ϖ = α p of every CV/FCV, and α_k(p) = ϖ_k/p
with the stationary points marked (``fig_dispersion_<preset>.png/.pdf``); the sampled branches
(``…_branches.csv``) and the exact resonances at 20 digits (``…_resonances.csv``).
"""

from __future__ import annotations

import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from trackstab_exact import api as ts  # noqa: E402
from trackstab_exact import plotting  # noqa: E402

PRESETS = ["track", "case1", "case2", "case3", "case4"]


PROVIDES = ("dispersion",)


def make(outdir: Path, fast: bool) -> list[Path]:
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    n = 300 if fast else 1500
    written = []
    for name in PRESETS:
        P = ts.TrackParams.preset(name)
        table = ts.critical_velocities(P, digits=20)
        fig = plotting.plot_dispersion(P, table, n=n, title=f"{name}: {P} (damping ignored)")
        stem = outdir / f"fig_dispersion_{name}"
        for ext in (".png", ".pdf"):
            fig.savefig(stem.with_suffix(ext), dpi=150)
            written.append(stem.with_suffix(ext))
        plt.close(fig)
        # data: the branches on the plotted p-axis, and the resonances
        p_max = max(2.0, 1.6 * max(float(r.p) for r in table))
        p = np.linspace(p_max / n, p_max, n)
        w = ts.dispersion_branches(P, p)
        a = ts.alpha_branches(P, p)
        path = outdir / f"fig_dispersion_{name}_branches.csv"
        with path.open("w", newline="") as fh:
            wr = csv.writer(fh)
            wr.writerow(["p", "w1", "w2", "w3", "alpha1", "alpha2", "alpha3"])
            for i in range(n):
                wr.writerow([f"{p[i]:.10g}", *(f"{x:.12g}" for x in w[i]), *(f"{x:.12g}" for x in a[i])])
        written.append(path)
        path = outdir / f"fig_dispersion_{name}_resonances.csv"
        table.to_csv(path)
        written.append(path)
    return written
