"""``trackstab critical``: critical velocity of a moving mass ηM (Sec. 3.2) — the lowest α at
which the motion becomes unstable, to any number of digits, and every unstable α-interval.
With physical units the velocities are also given in m/s and km/h, and the mass may be given
in kg (``--mass``)."""

from __future__ import annotations

import argparse

import mpmath

import trackstab_exact as ts
from trackstab_exact.cli.common import (add_mass_options, add_params_options, eta_M_from_args, params_from_args,
                                        print_scaling, velocity_text, with_units)

HELP = "critical velocity of a moving mass for a given ηM (lowest unstable α), Sec. 3.2"


def register(subparsers) -> None:
    ap = subparsers.add_parser(
        "critical", help=HELP, description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="Examples:\n  trackstab critical --preset case4 --damping 1e-6 --eta-M 60 --digits 15\n"
               "  trackstab critical --preset case3 --damping 0.01 --eta-M 60 --alpha 0.3 0.6 --intervals\n"
               "  trackstab critical --EI 6.4e6 --m 60 --m_s 228 --m_b 960 --k_p 48e6 --k_b 108e6 --k_f 60e6 "
               "--damping 0.01 --mass 3600 --alpha 0.05 1\n")
    add_params_options(ap)
    add_mass_options(ap)
    ap.add_argument("--alpha", nargs=2, metavar=("LO", "HI"), default=["0.05", "5"],
                    help="searched α-range (default 0.05 5)")
    ap.add_argument("--digits", type=int, default=15, help="correct digits of the result (default 15)")
    ap.add_argument("--intervals", action="store_true",
                    help="also list every unstable α-interval in the range (traces the whole range)")
    ap.add_argument("--csv", metavar="FILE", help="write the intervals (with --intervals) or the result")
    ap.set_defaults(func=run)


def run(args) -> int:
    params, scaling = params_from_args(args)
    print_scaling(scaling)
    eta_M = eta_M_from_args(args, scaling)
    r = ts.mass_critical_velocity(params, eta_M, tuple(args.alpha), digits=args.digits)
    print(with_units(r, scaling))
    v = velocity_text(r.alpha, scaling, min(args.digits, 15))
    print(f"alpha_cr = {mpmath.nstr(r.alpha, args.digits)}" + (f"  ({v})" if v else ""))
    if args.intervals:
        iv = ts.unstable_intervals(params, eta_M, tuple(args.alpha), digits=args.digits, progress=False)
        print(with_units(iv, scaling))
        if not iv.checked:
            print("warning: the argument principle disagreed with the branch count somewhere")
        if args.csv:
            with_units(iv, scaling).to_csv(args.csv)
            print(f"wrote {args.csv}")
    elif args.csv:
        with_units(r, scaling).to_csv(args.csv)
        print(f"wrote {args.csv}")
    return 0
