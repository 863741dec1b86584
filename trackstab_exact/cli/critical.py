"""``trackstab critical``: critical velocity of a moving mass ηM (Sec. 3.2) — the lowest α at
which the motion becomes unstable, to any number of digits, and every unstable α-interval."""

from __future__ import annotations

import argparse

import mpmath

import trackstab_exact as ts
from trackstab_exact.cli.common import add_params_options, params_from_args

HELP = "critical velocity of a moving mass for a given ηM (lowest unstable α), Sec. 3.2"


def register(subparsers) -> None:
    ap = subparsers.add_parser(
        "critical", help=HELP, description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="Examples:\n  trackstab critical --preset case4 --damping 1e-6 --eta-M 60 --digits 15\n"
               "  trackstab critical --preset case3 --damping 0.01 --eta-M 60 --alpha 0.3 0.6 --intervals\n")
    add_params_options(ap)
    ap.add_argument("--eta-M", dest="eta_M_value", required=True, help="mass ratio ηM = Mχ/m")
    ap.add_argument("--alpha", nargs=2, metavar=("LO", "HI"), default=["0.05", "5"],
                    help="searched α-range (default 0.05 5)")
    ap.add_argument("--digits", type=int, default=15, help="correct digits of the result (default 15)")
    ap.add_argument("--intervals", action="store_true",
                    help="also list every unstable α-interval in the range (traces the whole range)")
    ap.add_argument("--csv", metavar="FILE", help="write the intervals (with --intervals) or the result")
    ap.set_defaults(func=run)


def run(args) -> int:
    params, _scaling = params_from_args(args)
    r = ts.mass_critical_velocity(params, args.eta_M_value, tuple(args.alpha), digits=args.digits)
    print(r)
    print(f"alpha_cr = {mpmath.nstr(r.alpha, args.digits)}")
    if args.intervals:
        iv = ts.unstable_intervals(params, args.eta_M_value, tuple(args.alpha), digits=args.digits,
                                   progress=False)
        print(iv)
        if not iv.checked:
            print("warning: the argument principle disagreed with the branch count somewhere")
        if args.csv:
            iv.to_csv(args.csv)
            print(f"wrote {args.csv}")
    elif args.csv:
        r.to_csv(args.csv)
        print(f"wrote {args.csv}")
    return 0
