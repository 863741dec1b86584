"""``trackstab timeseries``: the deflection under the moving mass, w̃(0, τ).

Green's-function method with a contact spring (Sec. 4.2, Eqs. 99–117; one series per --green
κc) and/or the semi-analytical series (Eq. 120, --sam), on the grid τ = 0, --step, …, --tau-max,
with the RMS difference between each Green's series and the semi-analytical one.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

import trackstab_exact as ts
from trackstab_exact.cli.common import add_params_options, params_from_args
from trackstab_exact.results import format_table

HELP = "time series w(0, tau): Green's function with a contact spring and/or semi-analytical"


def register(subparsers) -> None:
    ap = subparsers.add_parser(
        "timeseries", help=HELP, description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="Examples (Fig. 21):\n"
               "  trackstab timeseries --preset case3 --damping 0.01 --alpha 0.46369 --eta-M 60 "
               "--tau-max 5000 --green 94.25049 9425.049 --sam --plot fig21.png --csv fig21.csv\n"
               "  trackstab timeseries --preset case4 --damping 1e-6 --alpha 0.4518 --eta-M 60 "
               "--tau-max 2000 --green 375 --step 1\n")
    add_params_options(ap)
    ap.add_argument("--alpha", required=True, help="velocity ratio α")
    ap.add_argument("--eta-M", dest="eta_M", required=True, help="moving-mass ratio ηM")
    ap.add_argument("--tau-max", dest="tau_max", type=float, required=True, help="final time τ")
    ap.add_argument("--step", type=float, default=5.0, help="output grid step (default 5, as the paper)")
    g = ap.add_argument_group("Green's-function method")
    g.add_argument("--green", nargs="+", metavar="KC", help="contact stiffnesses κc ('rigid' for a rigid contact)")
    g.add_argument("--dtau", default="0.0258", help="time step Δτ (default 0.0258, as the paper)")
    g.add_argument("--weights", choices=["cq", "exact", "paper"], default="cq",
                   help="discretization of the beam convolution (default cq: A-stable)")
    g.add_argument("--bilateral", action="store_true", help="linear spring (no loss of contact)")
    s = ap.add_argument_group("semi-analytical method (Eq. 120)")
    s.add_argument("--sam", action="store_true", help="compute the semi-analytical series")
    s.add_argument("--a", default="1e-4", help="Bromwich abscissa a (default 1e-4)")
    s.add_argument("--q-max", dest="q_max", default="2.5", help="upper q_r limit (default 2.5)")
    s.add_argument("--dq", default="5e-5", help="q_r step (default 5e-5)")
    ap.add_argument("--csv", metavar="FILE", help="write τ and every series on the output grid")
    ap.add_argument("--plot", metavar="FILE", help="plot the series")
    ap.set_defaults(func=run)


def run(args) -> int:
    params, _ = params_from_args(args)
    if not args.green and not args.sam:
        raise ValueError("give --green KC ... and/or --sam")
    if not (math.isfinite(args.tau_max) and args.tau_max > 0 and args.step > 0):
        raise ValueError("--tau-max and --step must be > 0")
    taus = np.arange(0.0, args.tau_max * (1 + 1e-12), args.step)
    cols = {"tau": taus}
    series = []
    sam = None
    if args.sam:
        sam = ts.sam_time_series(params, args.alpha, args.eta_M, taus, args.a, args.q_max, args.dq)
        cols["SAM"] = sam
    kernel = None
    for kc in args.green or []:
        kcv = None if kc.lower() == "rigid" else kc
        r = ts.green_time_series(params, args.alpha, args.eta_M, kcv, args.tau_max, args.dtau, weights=args.weights,
                                 unilateral=not args.bilateral, kernel=kernel)
        kernel = r.kernel
        series.append(r)
        cols[f"GFM_kc_{kc}"] = r.at(taus)
    rows = []
    for r, kc in zip(series, args.green or []):
        row = {"kappa_c": kc, "steps": r.tau.size - 1, "contact_lost_steps": int((~r.contact[1:]).sum()),
               "w(last)": float(r.w[-1]), "static": r.static_deflection}
        if sam is not None:
            row["rms_diff_vs_SAM_%"] = 100 * float(np.sqrt(np.mean((cols[f"GFM_kc_{kc}"] - sam) ** 2))
                                                 / np.sqrt(np.mean(sam ** 2)))
        rows.append(row)
    if sam is not None:
        rows.append({"kappa_c": "SAM (rigid)", "steps": taus.size, "contact_lost_steps": "",
                     "w(last)": float(sam[-1]), "static": "",
                     **({"rms_diff_vs_SAM_%": 0.0} if series else {})})
    print(format_table(rows, f"w(0, tau) up to tau = {args.tau_max} for {params} at α = {args.alpha}, "
                             f"ηM = {args.eta_M}"))
    if args.csv:
        import csv

        with open(args.csv, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(list(cols))
            for i in range(taus.size):
                w.writerow([f"{cols[c][i]:.12g}" for c in cols])
        print(f"wrote {args.csv}")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from trackstab_exact import plotting

        fig, ax = plt.subplots(figsize=(9, 3.8), layout="constrained")
        if series:
            plotting.plot_green_series(series, ax, sam=None if sam is None else (taus, sam),
                                       every=max(1, series[0].tau.size // 20000))
        else:
            ax.plot(taus, sam, ".-", ms=2, lw=0.6, label="SAM")
            ax.set_xlabel("τ")
            ax.set_ylabel("w̃(0, τ)")
            ax.legend(fontsize=7)
        fig.savefig(args.plot, dpi=150)
        plt.close(fig)
        print(f"wrote {args.plot}")
    return 0
