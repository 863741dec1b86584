"""``trackstab instability-lines``: instability lines of a moving mass in the α–ηM plane (Secs.
3.2, 5.2–5.4; Figs. 6, 7, 13–19), as :func:`trackstab_exact.instability_lines` traces them: a CSV
of the branches and a plot with the CV/FCV lines; with a contact spring κc between the mass and the
rail the levels are those of π − 2ηM q²(K + π/(2κc)); for a two-mass oscillator
(``--eta-w --eta-body --kappa-s --eta-d``) they are those of its effective flexibility, the level ηM
in units of its static mass ηw + ηb.  With physical units the α columns are also given as
velocities in m/s and km/h, the oscillator may be given in kg, N/m and N s/m
(``--wheel-mass --body-mass --k-s --c-s``) and the contact spring in N/m (``--k-c``)."""

from __future__ import annotations

import trackstab_exact as ts
from trackstab_exact.cli.common import (Command, RecordTable, add_alpha_options, add_column, add_command,
                                        add_contact_column, alpha_from_args,
                                        add_contact_options, add_params_options, add_vehicle_options, contact_text,
                                        kappa_c_from_args, params_from_args, print_scaling, refuse_without,
                                        vehicle_from_args, velocity_text, with_units)
from trackstab_exact.results import conversions_of, physical_records

COMMAND = Command("instability-lines", "ts.instability_lines",
                  "instability lines (branches in the α–ηM plane) of a moving mass, Figs. 6–7, 13–19",
                  aliases=("instability",))
HELP = COMMAND.help

#: the CSV columns (the header of an empty result)
CSV_COLUMNS = ("branch", "alpha", "q", "eta_M", "sign_dImK_dq")


def register(subparsers) -> None:
    ap = add_command(subparsers, COMMAND, __doc__, [
        "--preset case4 --damping 1e-6 --alpha 0.25 0.8 --eta-max 1e4 --csv lines.csv --plot lines.png",
        "--preset track --alpha 0.5 1.5 --eta-max 1000",
        "--preset case4 --damping 1e-6 --alpha 0.25 0.8 --eta-max 1e4 --kappa-c 1000",
        "--preset case3 --damping 0.1 --alpha 0.6 0.9 --eta-max 100 --eta-w 5 --eta-body 5 --kappa-s 0.5 "
        "--eta-d 0.2"])
    add_params_options(ap)
    add_contact_options(ap)
    add_vehicle_options(ap)
    add_alpha_options(ap, pair=True, default=["0.25", "0.8"], help="α-window (default 0.25 0.8)")
    ap.add_argument("--eta-max", default="1e4", help="top of the ηM window (default 1e4)")
    ap.add_argument("--slice-step", default="0.005", help="spacing of the seeding α-slices (default 0.005)")
    ap.add_argument("--digits", type=int, default=None,
                    help="re-solve every sample in ball arithmetic to this many digits")
    ap.add_argument("--serial", action="store_true", help="no process pool (slices computed here)")
    ap.add_argument("--csv", metavar="FILE", help="write every branch sample (branch, α, q, ηM, sign)")
    ap.add_argument("--plot", metavar="FILE", help="write the α–ηM plot (PNG, PDF, SVG …)")
    ap.add_argument("--no-resonances", action="store_true", help="do not compute/draw the CV/FCV lines")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    ap.set_defaults(func=run)


def run(args) -> int:
    refuse_without(args, "no_resonances", ("plot",), "without --plot: the CV/FCV lines are only drawn in the plot")
    params, scaling = params_from_args(args)
    print_scaling(scaling)
    alpha_from_args(args, scaling)
    vehicle = vehicle_from_args(args, scaling)  # the two-mass oscillator (its contact included) or None
    kappa_c = kappa_c_from_args(args, scaling) if vehicle is None else None
    lines = ts.instability_lines(params, tuple(args.alpha), args.eta_max, digits=args.digits,
                                 executor="serial" if args.serial else None, progress=not args.quiet,
                                 slice_step=args.slice_step, kappa_c=kappa_c, vehicle=vehicle)
    print(with_units(lines, scaling))
    window = f"α ∈ [{args.alpha[0]}, {args.alpha[1]}]"
    if scaling is not None:
        window += f" ({velocity_text(args.alpha[0], scaling, 6)} … {velocity_text(args.alpha[1], scaling, 6)[4:]})"
    contact = f"; {contact_text(kappa_c)}" if kappa_c is not None else ""
    if vehicle is not None:
        contact = f"; {vehicle.describe()} (ηM: its static mass ηw + ηb)"
    print(f"{lines.n_branches} branches ({lines.n_closed} closed) in {window}, "
          f"0 < ηM ≤ {args.eta_max}; {len(lines.slices)} slices, {lines.unmatched} unmatched crossings{contact}")
    if args.csv:
        rows = lines.sample_records()
        if scaling is not None:
            rows = physical_records(rows, conversions_of(scaling))  # speeds, f in Hz, masses in kg
        columns = (CSV_COLUMNS + (("kappa_c",) if kappa_c is not None else ())
                   + (("vehicle",) if vehicle is not None else ()))
        rows = add_column(add_contact_column(rows, kappa_c), "vehicle",
                          vehicle.describe() if vehicle is not None else None)
        RecordTable(tuple(rows), empty_columns=columns).write_csv(args.csv)
    if args.plot:
        _plot(lines, params, args, kappa_c, vehicle)
    return 0


def _plot(lines, params, args, kappa_c=None, vehicle=None) -> None:
    """The α–ηM plot with the moving-force CV/FCV lines (unless --no-resonances) into --plot,
    titled with the contact spring or the vehicle when there is one."""
    from trackstab_exact import plotting

    res = None
    if not args.no_resonances:
        try:
            res = ts.critical_velocities(params.undamped_copy(), digits=15)
        except ts.ResonanceCountError:
            res = None
    title = vehicle.describe() if vehicle is not None else contact_text(kappa_c) or None
    fig = plotting.plot_instability_lines(lines, res, title=title)
    fig.savefig(args.plot, dpi=150)
    print(f"wrote {args.plot}")
