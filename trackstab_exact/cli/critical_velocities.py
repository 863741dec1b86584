"""``trackstab critical-velocities``: exact critical velocities of a moving force (Sec. 3.3,
Table 3), as :func:`trackstab_exact.critical_velocities` computes them — the resonances CV/FCV of
the undamped steady state."""

from __future__ import annotations

import sys

import mpmath

import trackstab_exact as ts
from trackstab_exact.cli.common import Command, add_command, add_params_options, given, params_from_args, typed

COMMAND = Command("critical-velocities", "ts.critical_velocities",
                  "exact critical velocities (CV/FCV) of a moving force, Sec. 3.3 / Table 3",
                  aliases=("resonances",))
HELP = COMMAND.help


def register(subparsers) -> None:
    ap = add_command(subparsers, COMMAND, __doc__ + "\n\nDamping options are refused: the resonances are "
                     "those of the undamped steady state, which no damping changes.",
                     ["--preset case1 --digits 30",
                      "--mu-s 3.8 --mu-b 16 --kappa-p 0.8 --kappa-b 1.8 --eta-s 0.7 --plot disp.png"])
    add_params_options(ap)
    ap.add_argument("--digits", type=int, default=30, help="significant digits of α and p (default 30)")
    ap.add_argument("--csv", metavar="FILE", help="also write the table as CSV")
    ap.add_argument("--plot", metavar="FILE", help="write the dispersion diagram (PNG, PDF, SVG …)")
    ap.add_argument("--modal", action="store_true",
                    help="also run the independent modal route (Sec. 3.4) and print the agreement")
    ap.set_defaults(func=run)


#: the damping options (dimensionless and physical): no effect on the undamped resonances
DAMPING_OPTIONS = ("damping", "eta_p", "eta_b", "eta_f", "phys_c_p", "phys_c_b", "phys_c_f")


def run(args) -> int:
    if given(args, *DAMPING_OPTIONS):
        raise ValueError(f"{typed(args, *DAMPING_OPTIONS)} has no effect on the critical velocities: they are "
                         "the resonances of the undamped steady state (Sec. 3.3); drop the damping")
    params, scaling = params_from_args(args)
    try:
        table = ts.critical_velocities(params, digits=args.digits)
    except ts.ResonanceCountError as e:
        print(f"trackstab {args.command}: {e}", file=sys.stderr)
        return 3
    if scaling is not None:
        table = table.with_scaling(scaling)
        print(f"v_ref = {mpmath.nstr(scaling.v_ref, 12)} m/s, chi = {mpmath.nstr(scaling.chi, 12)} 1/m")
    print(table)
    if args.modal:
        modal = ts.modal_critical_velocities(params, digits=args.digits)
        agree = ts.resonance_agreement(table, modal)
        print(f"\nmodal route (Sec. 3.4): {len(modal)} pairs; kinds and branches "
              f"{'agree' if agree['labels_agree'] else 'DIFFER'}; agreement {agree['digits']:.1f} digits")
    if args.csv:
        table.to_csv(args.csv)
        print(f"wrote {args.csv}")
    if args.plot:
        from trackstab_exact import plotting

        fig = plotting.plot_dispersion(params, table, scaling=scaling)
        fig.savefig(args.plot, dpi=150)
        print(f"wrote {args.plot}")
    return 0
