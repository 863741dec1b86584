"""``trackstab flexibility``: the equivalent flexibility K(ξ, q) of Eq. 37 by residues."""

from __future__ import annotations

import argparse

import numpy as np

import trackstab_exact as ts
from trackstab_exact.cli.common import add_params_options, params_from_args
from trackstab_exact.results import format_table

HELP = "equivalent flexibility K(xi, q) by residues (float or certified precision)"


def register(subparsers) -> None:
    ap = subparsers.add_parser(
        "flexibility", help=HELP, description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="Examples:\n"
               "  trackstab flexibility --preset case4 --damping 1e-6 --alpha 0.4517 --q 0.05 --digits 30\n"
               "  trackstab flexibility --preset case3 --damping 0.01 --alpha 0.46 --q-range 0.001 2 2000 "
               "--plot K.png --csv K.csv\n")
    add_params_options(ap)
    ap.add_argument("--alpha", required=True, help="velocity ratio α")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--q", nargs="+", help="one or more q values (complex as e.g. 0.1-0.01j)")
    g.add_argument("--q-range", nargs=3, metavar=("LO", "HI", "N"), help="N equally spaced real q")
    ap.add_argument("--xi", default="0", help="position ξ (default 0)")
    ap.add_argument("--digits", type=int, help="precision mode: certified significant digits")
    ap.add_argument("--radiation", action="store_true",
                    help="undamped: limit of vanishing positive damping for poles on the real axis")
    ap.add_argument("--csv", metavar="FILE", help="write q, Re K, Im K as CSV")
    ap.add_argument("--plot", metavar="FILE", help="plot Re K, Im K against q")
    ap.set_defaults(func=run)


def _qvalues(args):
    if args.q_range:
        lo, hi, n = float(args.q_range[0]), float(args.q_range[1]), int(args.q_range[2])
        if not (np.isfinite(lo) and np.isfinite(hi)) or hi <= lo or n < 2:
            raise ValueError("--q-range needs LO < HI and N >= 2")
        return np.linspace(lo, hi, n)
    out = []
    for s in args.q:
        s = s.strip()
        out.append(complex(s) if ("j" in s) else s)
    return out


def run(args) -> int:
    params, _ = params_from_args(args)
    qs = _qvalues(args)
    rows = []
    if args.digits is None:
        qa = np.asarray([complex(x) if not isinstance(x, str) else complex(float(x)) for x in qs])
        K = ts.flexibility(params, float(args.alpha), qa if qa.size > 1 else qa[0], float(args.xi),
                           radiation=args.radiation)
        K = np.atleast_1d(K)
        for qv, kv in zip(qa, K):
            rows.append({"q": qv.real if qv.imag == 0 else qv, "Re K": kv.real, "Im K": kv.imag})
    else:
        for qv in qs:
            k = ts.flexibility(params, args.alpha, qv, args.xi, digits=args.digits, radiation=args.radiation)
            rows.append({"q": qv, "Re K": k.real.str(args.digits, radius=False),
                         "Im K": k.imag.str(args.digits, radius=False),
                         "radius": f"{max(float(k.real.rad()), float(k.imag.rad())):.2e}"})
    if len(rows) <= 50:
        print(format_table(rows, f"K(ξ={args.xi}, q) for {params} at α = {args.alpha}"))
    else:
        print(f"{len(rows)} values of K(ξ={args.xi}, q) at α = {args.alpha} (use --csv to save them)")
    if args.csv:
        import csv

        with open(args.csv, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        print(f"wrote {args.csv}")
    if args.plot:
        from trackstab_exact import plotting

        q = np.array([complex(r["q"]).real for r in rows])
        K = np.array([complex(float(r["Re K"]), float(r["Im K"])) for r in rows])
        fig = plotting.plot_flexibility(q, K, title=f"K(0, q), α = {args.alpha}")
        fig.savefig(args.plot, dpi=150)
        print(f"wrote {args.plot}")
    return 0
