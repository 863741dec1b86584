"""``trackstab timeseries``: the deflection under the moving mass, w̃(0, τ), as
:func:`trackstab_exact.green_time_series` and :func:`trackstab_exact.sam_time_series` compute it.

Green's-function method with a contact spring (Sec. 4.2, Eqs. 99–117; one series per --green
κc) and/or the semi-analytical series (Eq. 120, --sam: rigid contact, or one series per
--sam κc with a linear contact spring), on the grid τ = 0, --step, …, --tau-max, with the RMS
difference between each Green's series and a semi-analytical one: the semi-analytical series of
the same κc if there is one, else the rigid-contact one (as Fig. 21b compares the stiff spring
with the rigid contact).  A semi-analytical series with a spring is the linear (bilateral)
model: it is the Green's run of the same κc with --bilateral, or without it while the contact
holds (a run that loses contact is reported).  A time step --dtau, a quadrature step --dq or an
abscissa --a too coarse or too low for --rtol gives a warning with the value needed.  With
physical units the velocity is also given in m/s and km/h, and the mass may be given in kg
(``--mass``).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

import trackstab_exact as ts
from trackstab_exact.cli.common import (Command, add_alpha_options, add_command, add_mass_options, add_params_options,
                                        alpha_from_args, eta_M_from_args,
                                        params_from_args, print_scaling, refuse_without, velocity_text)
from trackstab_exact.green.arguments import contact_stiffness
from trackstab_exact.timeseries import DEFAULT_A, DEFAULT_DQ, DEFAULT_Q_MAX

COMMAND = Command("timeseries", "ts.green_time_series, ts.sam_time_series",
                  "time series w(0, tau): Green's function with a contact spring and/or semi-analytical")
HELP = COMMAND.help

#: options of one method (dest, option, default), refused without that method's --green / --sam
GREEN_OPTIONS = (("dtau", "--dtau", "0.0258"), ("weights", "--weights", "cq"), ("bilateral", "--bilateral", False))
SAM_OPTIONS = (("a", "--a", DEFAULT_A), ("q_max", "--q-max", DEFAULT_Q_MAX), ("dq", "--dq", DEFAULT_DQ))


def register(subparsers) -> None:
    ap = add_command(subparsers, COMMAND, __doc__, [  # Fig. 21
        "--preset case3 --damping 0.01 --alpha 0.46369 --eta-M 60 --tau-max 5000 --green 94.25049 9425.049 "
        "--sam --plot fig21.png --csv fig21.csv",
        "--preset case3 --damping 0.01 --alpha 0.46369 --eta-M 60 --tau-max 5000 --green 94.25049 --bilateral "
        "--sam 94.25049",
        "--preset case4 --damping 1e-6 --alpha 0.4518 --eta-M 60 --tau-max 2000 --green 375 --step 1"])
    add_params_options(ap)
    add_alpha_options(ap, help="velocity ratio α")
    add_mass_options(ap)
    ap.add_argument("--tau-max", dest="tau_max", type=float, required=True, help="final time τ")
    ap.add_argument("--step", type=float, default=5.0, help="output grid step (default 5, as the paper)")
    ap.add_argument("--rtol", type=float, default=1e-3,
                    help="requested relative accuracy of every series: coarser --dtau/--dq/--q-max, or an "
                         "--a below the growth rate, warn (default 1e-3)")
    g = ap.add_argument_group("Green's-function method")
    g.add_argument("--green", nargs="+", metavar="KC", help="contact stiffnesses κc ('rigid' for a rigid contact)")
    g.add_argument("--dtau", default=None, help="time step Δτ (default 0.0258, as the paper)")
    g.add_argument("--weights", choices=["cq", "exact", "paper"], default=None,
                   help="discretization of the beam convolution (default cq: A-stable)")
    g.add_argument("--bilateral", action="store_true", default=None, help="linear spring (no loss of contact: contact_lost_steps is left empty)")
    s = ap.add_argument_group("semi-analytical method (Eq. 120)")
    s.add_argument("--sam", nargs="*", metavar="KC",
                   help="compute the semi-analytical series: with no KC for the rigid contact, else one series "
                        "per contact stiffness κc of a linear spring ('rigid' for the rigid contact)")
    s.add_argument("--a", default=None,
                   help=f"Bromwich abscissa a, above the growth rate of an unstable motion (default {DEFAULT_A})")
    s.add_argument("--q-max", dest="q_max", default=None, help=f"upper q_r limit (default {DEFAULT_Q_MAX})")
    s.add_argument("--dq", default=None, help=f"q_r step (default {DEFAULT_DQ})")
    ap.add_argument("--csv", metavar="FILE", help="write τ and every series on the output grid")
    ap.add_argument("--plot", metavar="FILE", help="plot the series")
    ap.set_defaults(func=run)


def _contact(option: str, text: str):
    """κc of one KC of ``option`` (a Fraction), or None for 'rigid'."""
    if text.strip().lower() == "rigid":
        return None
    try:
        return contact_stiffness(text)
    except ValueError:
        raise ValueError(f"{option}: {text!r} is not a contact stiffness: give κc > 0 or 'rigid'") from None


def _contacts(option: str, texts) -> list:
    """The κc of every KC of ``option``, each value once."""
    values = [_contact(option, t) for t in texts]
    for i, v in enumerate(values):
        if v in values[:i]:
            raise ValueError(f"{option} lists the contact {texts[i]!r} twice (as {texts[values.index(v)]!r})")
    return values


@dataclass
class SeriesSet:
    """Every computed series on the output grid: the Green's runs (one per κc, labelled as given)
    and the semi-analytical ones (one per --sam κc, labelled as given; 'rigid' for the rigid contact)."""

    taus: np.ndarray
    green: list = field(default_factory=list)
    kappa_c: list = field(default_factory=list)
    sam: list = field(default_factory=list)
    sam_kappa_c: list = field(default_factory=list)

    def sam_reference(self, r):
        """(label, series) of the semi-analytical series a Green's run ``r`` is compared with: the
        one of the same κc, else the rigid-contact one; None when there is neither."""
        for kc, s in zip(self.sam_kappa_c, self.sam):
            if s.kappa_c == r.kappa_c:
                return kc, s
        for kc, s in zip(self.sam_kappa_c, self.sam):
            if s.kappa_c is None:
                return kc, s
        return None

    @staticmethod
    def sam_column(kc: str, s) -> str:
        return "SAM" if s.kappa_c is None else f"SAM_kc_{kc}"

    def columns(self, units: "PhysicalFactors | None" = None) -> dict:
        """Column name → values on the grid (the CSV's columns); with ``units``, the time in s
        (``t_s``) after τ and each series in mm (``<name>_mm``) after it."""
        cols = {"tau": self.taus}
        if units is not None:
            cols["t_s"] = self.taus * units.seconds
        series = [(self.sam_column(kc, s), s.values) for kc, s in zip(self.sam_kappa_c, self.sam)]
        series += [(f"GFM_kc_{kc}", r.at(self.taus)) for kc, r in zip(self.kappa_c, self.green)]
        for name, values in series:
            cols[name] = values
            if units is not None:
                cols[f"{name}_mm"] = values * units.millimetres
        return cols

    def summary_rows(self, units: "PhysicalFactors | None" = None) -> list[dict]:
        """One row per series: steps, contact loss, last value, step error, RMS difference to SAM;
        with ``units``, the last value and the static deflection in mm too."""
        rows = [self._green_row(kc, r) for kc, r in zip(self.kappa_c, self.green)]
        used = {id(ref[1]) for ref in map(self.sam_reference, self.green) if ref is not None}
        for kc, sam in zip(self.sam_kappa_c, self.sam):
            label = "SAM (rigid)" if sam.kappa_c is None else f"SAM (κc = {kc})"
            row = {"kappa_c": label, "steps": self.taus.size, "contact_lost_steps": "",
                   "w(last)": float(sam[-1]), "static": ""}
            if self.green:
                err = max(sam.error_alias, sam.error_truncation, sam.error_causality, sam.error_rounding)
                row["step_error"] = f"{err:.1e}"
                row["rms_diff_vs_SAM_%"] = 0.0 if id(sam) in used else ""
                row["SAM_ref"] = ""
            rows.append(row)
        return rows if units is None else [units.row_in_mm(r) for r in rows]

    def _green_row(self, kc, r) -> dict:
        lost = int((~r.contact[1:]).sum()) if r.unilateral else ""  # a linear spring holds on
        row = {"kappa_c": kc, "steps": r.tau.size - 1, "contact_lost_steps": lost,
               "w(last)": float(r.w[-1]), "static": r.static_deflection,
               "step_error": "" if r.dtau_error is None else f"{r.dtau_error:.1e}"}
        if self.sam:
            ref = self.sam_reference(r)
            if ref is None:
                row["rms_diff_vs_SAM_%"], row["SAM_ref"] = "", ""
            else:
                sam = ref[1]
                row["rms_diff_vs_SAM_%"] = 100 * float(np.sqrt(np.mean((r.at(self.taus) - sam) ** 2))
                                                     / np.sqrt(np.mean(sam ** 2)))
                row["SAM_ref"] = "rigid" if sam.kappa_c is None else ref[0]
        return row


@dataclass(frozen=True)
class PhysicalFactors:
    """Seconds per unit of τ and millimetres per unit of w̃ (w_st of the moving mass's weight M g,
    :meth:`~trackstab_exact.scaling.PhysicalScaling.unit_conversions`) of the printed series."""

    seconds: float
    millimetres: float

    @classmethod
    def of(cls, scaling, eta_M) -> "PhysicalFactors | None":
        if scaling is None:
            return None
        units = scaling.unit_conversions(scaling.weight_of_eta_M(eta_M))
        return cls(float(units["time"][0].factor), float(units["deflection"][0].factor))

    def row_in_mm(self, row: dict) -> dict:
        """A summary row with ``w(last)_mm`` and ``static_mm`` after their columns."""
        out = {}
        for k, v in row.items():
            out[k] = v
            if k in ("w(last)", "static"):
                out[f"{k}_mm"] = v * self.millimetres if isinstance(v, float) else ""
        return out


def _check_options(args) -> None:
    """Refuse a method's options without the method (they would be ignored)."""
    for method, flag, options in ((args.green, "--green KC ...", GREEN_OPTIONS), (args.sam, "--sam", SAM_OPTIONS)):
        for dest, option, default in options:
            if getattr(args, dest) is None:
                setattr(args, dest, default)
            elif method is None:
                raise ValueError(f"{option} is an option of {flag}, which is not given")


def run(args) -> int:
    if args.green is None and args.sam is None:
        raise ValueError("give --green KC ... and/or --sam [KC ...]")
    _check_options(args)
    args.green_contacts = _contacts("--green", args.green or [])
    refuse_without(args, "bilateral", any(kc is not None for kc in args.green_contacts),
                   f"with --green {' '.join(args.green or [])}: a rigid contact has no spring to lose contact")
    args.sam = args.sam if args.sam is None or args.sam else ["rigid"]
    args.sam_contacts = _contacts("--sam", args.sam or [])
    params, scaling = params_from_args(args)
    if not (math.isfinite(args.tau_max) and args.tau_max > 0 and args.step > 0):
        raise ValueError("--tau-max and --step must be > 0")
    print_scaling(scaling)
    alpha_from_args(args, scaling)
    args.eta_M = eta_M_from_args(args, scaling)
    series = _compute(params, args)
    _warn_lost_contact(series)
    v = velocity_text(args.alpha, scaling)
    units = PhysicalFactors.of(scaling, args.eta_M)
    span = "" if units is None else f" ({args.tau_max * units.seconds:.6g} s; w in mm for the weight M g)"
    print(ts.format_table(series.summary_rows(units), f"w(0, tau) up to tau = {args.tau_max:g}{span} for {params} at "
                          f"α = {args.alpha}" + (f" ({v})" if v else "") + f", ηM = {args.eta_M}"))
    if args.csv:
        _write_csv(series.columns(units), args.csv)
    if args.plot:
        _plot(series, args.plot, units)
    return 0


def _compute(params, args) -> SeriesSet:
    """The semi-analytical series (--sam) and one Green's run per --green κc (sharing one kernel)."""
    out = SeriesSet(np.arange(0.0, args.tau_max * (1 + 1e-12), args.step))
    for kc, kcv in zip(args.sam or [], args.sam_contacts):
        out.sam.append(ts.sam_time_series(params, args.alpha, args.eta_M, out.taus, args.a, args.q_max, args.dq,
                                          kappa_c=kcv, rtol=args.rtol))
        out.sam_kappa_c.append(kc)
    kernel = None
    for kc, kcv in zip(args.green or [], args.green_contacts):
        r = ts.green_time_series(params, args.alpha, args.eta_M, kcv, args.tau_max, args.dtau, weights=args.weights,
                                 unilateral=not args.bilateral, kernel=kernel, rtol=args.rtol)
        kernel = r.kernel
        out.green.append(r)
        out.kappa_c.append(kc)
    return out


def _warn_lost_contact(series: SeriesSet) -> None:
    """A Green's run that lost contact differs from the linear-spring semi-analytical series."""
    for kc, r in zip(series.kappa_c, series.green):
        ref = series.sam_reference(r)
        lost = int((~r.contact[1:]).sum()) if r.unilateral else 0
        if ref is not None and r.kappa_c is not None and ref[1].kappa_c == r.kappa_c and lost:
            warnings.warn(f"the Green's run with κc = {kc} loses contact on {lost} steps, which the semi-analytical "
                          "series (a linear spring) does not: their difference is the loss of contact, not an "
                          "error (--bilateral compares the same model)", UserWarning, stacklevel=2)


def _write_csv(cols: dict, path) -> None:
    import csv

    n = len(cols["tau"])
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(list(cols))
        for i in range(n):
            w.writerow([f"{cols[c][i]:.12g}" for c in cols])
    print(f"wrote {path}")


def _plot(series: SeriesSet, path, units: PhysicalFactors | None = None) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from trackstab_exact import plotting

    fig, ax = plt.subplots(figsize=(9, 3.8), layout="constrained")
    labels = ["SAM" if s.kappa_c is None else f"SAM κc = {kc}" for kc, s in zip(series.sam_kappa_c, series.sam)]
    if series.green:
        one = (series.taus, series.sam[0]) if len(series.sam) == 1 else None
        plotting.plot_green_series(series.green, ax, sam=one, sam_label=labels[0] if one else "SAM",
                                   every=max(1, series.green[0].tau.size // 20000))
        if len(series.sam) > 1:
            for lab, s in zip(labels, series.sam):
                ax.plot(series.taus, s, ".", ms=2.5, label=lab)
            ax.legend(fontsize=7, loc="best")
    else:
        for lab, s in zip(labels, series.sam):
            ax.plot(series.taus, s, ".-", ms=2, lw=0.6, label=lab)
        ax.set_xlabel("τ")
        ax.set_ylabel("w̃(0, τ)")
        ax.legend(fontsize=7)
    if units is not None:  # the physical scales on the opposite axes
        sec, mm = units.seconds, units.millimetres
        ax.secondary_xaxis("top", functions=(lambda t: t * sec, lambda t: t / sec)).set_xlabel("t [s]")
        ax.secondary_yaxis("right", functions=(lambda w: w * mm, lambda w: w / mm)).set_ylabel("w [mm]")
    fig.savefig(path, dpi=150)
    plt.close(fig)
    print(f"wrote {path}")
