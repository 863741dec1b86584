"""``trackstab timeseries``: the deflection under the moving mass, w̃(0, τ).

Green's-function method with a contact spring (Sec. 4.2, Eqs. 99–117; one series per --green
κc) and/or the semi-analytical series (Eq. 120, --sam), on the grid τ = 0, --step, …, --tau-max,
with the RMS difference between each Green's series and the semi-analytical one.  A time step
--dtau or a quadrature step --dq too coarse for --rtol gives a warning with the value needed.
With physical units the velocity is also given in m/s and km/h, and the mass may be given in kg
(``--mass``).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

import trackstab_exact as ts
from trackstab_exact.cli.common import (add_mass_options, add_params_options, eta_M_from_args, params_from_args,
                                        print_scaling, velocity_text)
from trackstab_exact.results import format_table
from trackstab_exact.timeseries import DEFAULT_A, DEFAULT_DQ, DEFAULT_Q_MAX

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
    add_mass_options(ap)
    ap.add_argument("--tau-max", dest="tau_max", type=float, required=True, help="final time τ")
    ap.add_argument("--step", type=float, default=5.0, help="output grid step (default 5, as the paper)")
    ap.add_argument("--rtol", type=float, default=1e-3,
                    help="requested relative accuracy of every series: coarser --dtau/--dq/--q-max warn "
                         "(default 1e-3)")
    g = ap.add_argument_group("Green's-function method")
    g.add_argument("--green", nargs="+", metavar="KC", help="contact stiffnesses κc ('rigid' for a rigid contact)")
    g.add_argument("--dtau", default="0.0258", help="time step Δτ (default 0.0258, as the paper)")
    g.add_argument("--weights", choices=["cq", "exact", "paper"], default="cq",
                   help="discretization of the beam convolution (default cq: A-stable)")
    g.add_argument("--bilateral", action="store_true", help="linear spring (no loss of contact)")
    s = ap.add_argument_group("semi-analytical method (Eq. 120)")
    s.add_argument("--sam", action="store_true", help="compute the semi-analytical series")
    s.add_argument("--a", default=DEFAULT_A, help=f"Bromwich abscissa a (default {DEFAULT_A})")
    s.add_argument("--q-max", dest="q_max", default=DEFAULT_Q_MAX, help=f"upper q_r limit (default {DEFAULT_Q_MAX})")
    s.add_argument("--dq", default=DEFAULT_DQ, help=f"q_r step (default {DEFAULT_DQ})")
    ap.add_argument("--csv", metavar="FILE", help="write τ and every series on the output grid")
    ap.add_argument("--plot", metavar="FILE", help="plot the series")
    ap.set_defaults(func=run)


def run(args) -> int:
    params, scaling = params_from_args(args)
    if not args.green and not args.sam:
        raise ValueError("give --green KC ... and/or --sam")
    if not (math.isfinite(args.tau_max) and args.tau_max > 0 and args.step > 0):
        raise ValueError("--tau-max and --step must be > 0")
    print_scaling(scaling)
    args.eta_M = eta_M_from_args(args, scaling)
    taus = np.arange(0.0, args.tau_max * (1 + 1e-12), args.step)
    cols = {"tau": taus}
    series = []
    sam = None
    if args.sam:
        sam = ts.sam_time_series(params, args.alpha, args.eta_M, taus, args.a, args.q_max, args.dq, rtol=args.rtol)
        cols["SAM"] = sam.values
    kernel = None
    for kc in args.green or []:
        kcv = None if kc.lower() == "rigid" else kc
        r = ts.green_time_series(params, args.alpha, args.eta_M, kcv, args.tau_max, args.dtau, weights=args.weights,
                                 unilateral=not args.bilateral, kernel=kernel, rtol=args.rtol)
        kernel = r.kernel
        series.append(r)
        cols[f"GFM_kc_{kc}"] = r.at(taus)
    rows = []
    for r, kc in zip(series, args.green or []):
        row = {"kappa_c": kc, "steps": r.tau.size - 1, "contact_lost_steps": int((~r.contact[1:]).sum()),
               "w(last)": float(r.w[-1]), "static": r.static_deflection,
               "step_error": "" if r.dtau_error is None else f"{r.dtau_error:.1e}"}
        if sam is not None:
            row["rms_diff_vs_SAM_%"] = 100 * float(np.sqrt(np.mean((cols[f"GFM_kc_{kc}"] - sam) ** 2))
                                                 / np.sqrt(np.mean(sam ** 2)))
        rows.append(row)
    if sam is not None:
        rows.append({"kappa_c": "SAM (rigid)", "steps": taus.size, "contact_lost_steps": "",
                     "w(last)": float(sam[-1]), "static": "",
                     **({"step_error": f"{max(sam.error_alias, sam.error_truncation):.1e}"} if series else {}),
                     **({"rms_diff_vs_SAM_%": 0.0} if series else {})})
    v = velocity_text(args.alpha, scaling)
    print(format_table(rows, f"w(0, tau) up to tau = {args.tau_max:g} for {params} at α = {args.alpha}"
                             + (f" ({v})" if v else "") + f", ηM = {args.eta_M}"))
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
