"""Fig. 20: D-decomposition for Case 3 (ηp = ηb = ηf = 0.01, ηM = 60) at α = 0.46369 (stable)
and α = 0.46370 (unstable) — Sec. 5.5.

Top: the whole curve (Re Z(α, ±iq), Im Z(α, ±iq)); bottom: the window around (1, 0) where
the verdict is decided, with the curve Z(α, ζ ± iq) (ζ > 0, dashed) on the unstable side.
Writes ``fig_20.png/.pdf`` and the sampled curves ``fig_20_curves.csv``.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from trackstab_exact import api as ts  # noqa: E402
from trackstab_exact import plotting  # noqa: E402

from trackstab_exact.paper_values import CASE3_STABILITY  # noqa: E402


PROVIDES = (20,)


def make(outdir: Path, fast: bool) -> list[Path]:
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    P = ts.TrackParams.preset("case3").with_damping(CASE3_STABILITY["damping"])
    eM = CASE3_STABILITY["eta_M"]
    fig, axs = plt.subplots(2, 2, figsize=(10, 9), layout="constrained")
    results = []
    for j, (key, tag) in enumerate((("stable", "a"), ("unstable", "b"))):
        a = CASE3_STABILITY[key]
        res = ts.d_decomposition(P, a, eM)
        results.append(res)
        plotting.plot_d_decomposition(res, axs[0, j], title=f"({tag}) α = {float(a):.5f}: "
                                      + ("stable" if res.stable else "unstable"))
        plotting.plot_d_decomposition(res, axs[1, j], zoom="auto", legend=(j == 0),
                                      title=f"({tag}) near (1, 0): closest distance {res.closest_distance:.3g}")
    fig.suptitle("Fig. 20 — Case 3, ηp = ηb = ηf = 0.01, ηM = 60 (Green's route, Eq. 98)", fontsize=10)
    written = []
    for ext in (".png", ".pdf"):
        path = outdir / f"fig_20{ext}"
        fig.savefig(path, dpi=150)
        written.append(path)
    plt.close(fig)
    path = outdir / "fig_20_curves.csv"
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["alpha", "q", "Re_Z", "Im_Z", "zeta", "Re_Z_shifted", "Im_Z_shifted", "unstable_roots"])
        for res in results:
            for qv, zv, zs in zip(res.q, res.z, res.z_shifted):
                w.writerow([float(res.alpha), f"{qv:.12g}", f"{zv.real:.15g}", f"{zv.imag:.15g}",
                            f"{res.zeta:.6g}", f"{zs.real:.15g}", f"{zs.imag:.15g}", res.unstable_roots])
    written.append(path)
    return written
