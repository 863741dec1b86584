"""``trackstab mass-critical-velocity``: critical velocity of a moving mass ηM (Sec. 3.2), as
:func:`trackstab_exact.mass_critical_velocity` computes it — the lowest α at which the motion
becomes unstable, to any number of digits — and, with ``--intervals``, every unstable α-interval
(:func:`trackstab_exact.unstable_intervals`), optionally with a contact spring κc between the mass
and the rail, or of a two-mass oscillator (a wheel and a body on a primary suspension,
``--eta-w --eta-body --kappa-s --eta-d``) instead of the rigid mass.  With physical units the
velocities are also given in m/s and km/h, the mass may be given in kg (``--mass``), the
oscillator in kg, N/m and N s/m (``--wheel-mass --body-mass --k-s --c-s``) and the contact spring
in N/m (``--k-c``)."""

from __future__ import annotations

import sys

import mpmath

import trackstab_exact as ts
from trackstab_exact.cli.common import (Command, RecordTable, add_alpha_options, add_column, add_command,
                                        add_contact_column, alpha_from_args,
                                        add_contact_options, add_mass_options, add_params_options,
                                        add_vehicle_options, check_eta_M, moving_mass_from_args, one_line,
                                        params_from_args, print_scaling, velocity_text, with_units)
from trackstab_exact.results import cell_text

COMMAND = Command("mass-critical-velocity", "ts.mass_critical_velocity",
                  "critical velocity of a moving mass for a given ηM (lowest unstable α), Sec. 3.2",
                  aliases=("critical",))
HELP = COMMAND.help


def register(subparsers) -> None:
    ap = add_command(subparsers, COMMAND, __doc__, [
        "--preset case4 --damping 1e-6 --eta-M 60 --digits 15",
        "--preset case3 --damping 0.01 --eta-M 60 --alpha 0.3 0.6 --intervals",
        "--preset case4 --damping 1e-6 --eta-M 60 --kappa-c 1000",
        "--preset case4 --damping 1e-6 --eta-M 1e12 --allow-incomplete",
        "--preset case3 --damping 0.1 --eta-w 5 --eta-body 5 --kappa-s 0.5 --eta-d 0.2 --alpha 0.6 0.9",
        "--EI 6.4e6 --m 60 --m_s 228 --m_b 960 --k_p 48e6 --k_b 108e6 --k_f 60e6 --damping 0.01 --mass 3600 "
        "--alpha 0.05 1"])
    add_params_options(ap)
    add_mass_options(ap, required=False)
    add_contact_options(ap)
    add_vehicle_options(ap)
    add_alpha_options(ap, pair=True, default=["0.05", "5"], help="searched α-range (default 0.05 5)")
    ap.add_argument("--digits", type=int, default=15, help="correct digits of the result (default 15)")
    ap.add_argument("--intervals", action="store_true",
                    help="also list every unstable α-interval in the range (traces the whole range)")
    ap.add_argument("--csv", metavar="FILE", help="write the intervals (with --intervals) or the result")
    ap.add_argument("--allow-incomplete", action="store_true",
                    help="print the result even when the search below it is not complete (marked "
                         "complete=False, with a warning); without it such a search is an error")
    ap.set_defaults(func=run)


def run(args) -> int:
    params, scaling = params_from_args(args)
    print_scaling(scaling)
    alpha_from_args(args, scaling)
    mass, kappa_c = moving_mass_from_args(args, scaling)  # ηM and κc, or the oscillator and None
    if not isinstance(mass, ts.TwoMassOscillator):
        check_eta_M(args, mass)
    r = ts.mass_critical_velocity(params, mass, tuple(args.alpha), digits=args.digits, kappa_c=kappa_c,
                                  strict=not args.allow_incomplete)
    print(with_units(r, scaling))
    if not r.complete:
        print(f"trackstab {args.command}: warning: the result is incomplete (complete=False): "
              f"{one_line(r.completeness) or 'the search below it rests on an unresolved piece'}", file=sys.stderr)
    v = velocity_text(r.alpha, scaling, min(args.digits, 15))
    print(f"alpha_cr = {mpmath.nstr(r.alpha, args.digits)}" + (f"  ({v})" if v else ""))
    if args.intervals:
        intervals = ts.unstable_intervals(params, mass, tuple(args.alpha), digits=args.digits, progress=False,
                                          kappa_c=kappa_c)
        rows = interval_rows(intervals, scaling)
        print(ts.format_table([_shown_row(row) for row in rows], intervals.table_title))
        if not intervals.checked:
            print("warning: the argument principle disagreed with the branch count somewhere")
    if args.csv:
        vehicle = mass.describe() if isinstance(mass, ts.TwoMassOscillator) else None
        if args.intervals:  # with the marks of the range ends (and κc or the vehicle, when given)
            RecordTable(tuple(add_column(add_contact_column(rows, kappa_c), "vehicle", vehicle))).write_csv(args.csv)
        else:
            with_units(r, scaling).to_csv(args.csv)
            print(f"wrote {args.csv}")
    return 0


def interval_rows(intervals, scaling) -> list[dict]:
    """The rows of the unstable intervals (in physical units too, with them), with the columns
    ``lo_is_range_start`` and ``hi_is_range_end``
    (:meth:`~trackstab_exact.instability.intervals.UnstableIntervals.range_marks`)."""
    return with_units(intervals, scaling).table_rows()


def _shown_row(row: dict) -> dict:
    """A row of :func:`interval_rows` as printed: the range ends marked in the α column, the two
    mark columns dropped."""
    shown = {k: v for k, v in row.items() if k not in ("lo_is_range_start", "hi_is_range_end")}
    if row["lo_is_range_start"]:
        shown["alpha_lo"] = f"{cell_text(row['alpha_lo'])} (range start)"
    if row["hi_is_range_end"]:
        shown["alpha_hi"] = f"{cell_text(row['alpha_hi'])} (range end)"
    return shown
