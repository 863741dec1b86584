"""``trackstab timeseries``: the deflection under the moving mass, w̃(0, τ), as
:func:`trackstab_exact.green_time_series` and :func:`trackstab_exact.sam_time_series` compute it.

Green's-function method with a contact spring (Sec. 4.2, Eqs. 99–117; one series per --green
κc) and/or the semi-analytical series (Eq. 120, --sam), on the grid τ = 0, --step, …, --tau-max,
with the RMS difference between each Green's series and the semi-analytical one.  A time step
--dtau or a quadrature step --dq too coarse for --rtol gives a warning with the value needed.
With physical units the velocity is also given in m/s and km/h, and the mass may be given in kg
(``--mass``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

import trackstab_exact as ts
from trackstab_exact.cli.common import (Command, add_command, add_mass_options, add_params_options, eta_M_from_args,
                                        params_from_args, print_scaling, velocity_text)
from trackstab_exact.timeseries import DEFAULT_A, DEFAULT_DQ, DEFAULT_Q_MAX

COMMAND = Command("timeseries", "ts.green_time_series, ts.sam_time_series",
                  "time series w(0, tau): Green's function with a contact spring and/or semi-analytical")
HELP = COMMAND.help


def register(subparsers) -> None:
    ap = add_command(subparsers, COMMAND, __doc__, [  # Fig. 21
        "--preset case3 --damping 0.01 --alpha 0.46369 --eta-M 60 --tau-max 5000 --green 94.25049 9425.049 "
        "--sam --plot fig21.png --csv fig21.csv",
        "--preset case4 --damping 1e-6 --alpha 0.4518 --eta-M 60 --tau-max 2000 --green 375 --step 1"])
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


@dataclass
class SeriesSet:
    """Every computed series on the output grid: the Green's runs (one per κc, labelled as given)
    and the semi-analytical series (or None)."""

    taus: np.ndarray
    green: list = field(default_factory=list)
    kappa_c: list = field(default_factory=list)
    sam: object = None

    def columns(self) -> dict:
        """Column name → values on the grid (the CSV's columns)."""
        cols = {"tau": self.taus}
        if self.sam is not None:
            cols["SAM"] = self.sam.values
        for kc, r in zip(self.kappa_c, self.green):
            cols[f"GFM_kc_{kc}"] = r.at(self.taus)
        return cols

    def summary_rows(self) -> list[dict]:
        """One row per series: steps, contact loss, last value, step error, RMS difference to SAM."""
        rows = [self._green_row(kc, r) for kc, r in zip(self.kappa_c, self.green)]
        if self.sam is not None:
            sam = self.sam
            rows.append({"kappa_c": "SAM (rigid)", "steps": self.taus.size, "contact_lost_steps": "",
                         "w(last)": float(sam[-1]), "static": "",
                         **({"step_error": f"{max(sam.error_alias, sam.error_truncation):.1e}"} if self.green else {}),
                         **({"rms_diff_vs_SAM_%": 0.0} if self.green else {})})
        return rows

    def _green_row(self, kc, r) -> dict:
        row = {"kappa_c": kc, "steps": r.tau.size - 1, "contact_lost_steps": int((~r.contact[1:]).sum()),
               "w(last)": float(r.w[-1]), "static": r.static_deflection,
               "step_error": "" if r.dtau_error is None else f"{r.dtau_error:.1e}"}
        if self.sam is not None:
            row["rms_diff_vs_SAM_%"] = 100 * float(np.sqrt(np.mean((r.at(self.taus) - self.sam) ** 2))
                                                 / np.sqrt(np.mean(self.sam ** 2)))
        return row


def run(args) -> int:
    params, scaling = params_from_args(args)
    if not args.green and not args.sam:
        raise ValueError("give --green KC ... and/or --sam")
    if not (math.isfinite(args.tau_max) and args.tau_max > 0 and args.step > 0):
        raise ValueError("--tau-max and --step must be > 0")
    print_scaling(scaling)
    args.eta_M = eta_M_from_args(args, scaling)
    series = _compute(params, args)
    v = velocity_text(args.alpha, scaling)
    print(ts.format_table(series.summary_rows(), f"w(0, tau) up to tau = {args.tau_max:g} for {params} at "
                          f"α = {args.alpha}" + (f" ({v})" if v else "") + f", ηM = {args.eta_M}"))
    if args.csv:
        _write_csv(series.columns(), args.csv)
    if args.plot:
        _plot(series, args.plot)
    return 0


def _compute(params, args) -> SeriesSet:
    """The semi-analytical series (--sam) and one Green's run per --green κc (sharing one kernel)."""
    out = SeriesSet(np.arange(0.0, args.tau_max * (1 + 1e-12), args.step))
    if args.sam:
        out.sam = ts.sam_time_series(params, args.alpha, args.eta_M, out.taus, args.a, args.q_max, args.dq,
                                     rtol=args.rtol)
    kernel = None
    for kc in args.green or []:
        kcv = None if kc.lower() == "rigid" else kc
        r = ts.green_time_series(params, args.alpha, args.eta_M, kcv, args.tau_max, args.dtau, weights=args.weights,
                                 unilateral=not args.bilateral, kernel=kernel, rtol=args.rtol)
        kernel = r.kernel
        out.green.append(r)
        out.kappa_c.append(kc)
    return out


def _write_csv(cols: dict, path) -> None:
    import csv

    n = len(cols["tau"])
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(list(cols))
        for i in range(n):
            w.writerow([f"{cols[c][i]:.12g}" for c in cols])
    print(f"wrote {path}")


def _plot(series: SeriesSet, path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from trackstab_exact import plotting

    fig, ax = plt.subplots(figsize=(9, 3.8), layout="constrained")
    if series.green:
        sam = None if series.sam is None else (series.taus, series.sam)
        plotting.plot_green_series(series.green, ax, sam=sam, every=max(1, series.green[0].tau.size // 20000))
    else:
        ax.plot(series.taus, series.sam, ".-", ms=2, lw=0.6, label="SAM")
        ax.set_xlabel("τ")
        ax.set_ylabel("w̃(0, τ)")
        ax.legend(fontsize=7)
    fig.savefig(path, dpi=150)
    plt.close(fig)
    print(f"wrote {path}")
