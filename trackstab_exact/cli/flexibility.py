"""``trackstab flexibility``: the equivalent flexibility K(ξ, q) of Eq. 37 by residues, as
:func:`trackstab_exact.flexibility` computes it (float, or certified to ``--digits``)."""

from __future__ import annotations

import numpy as np

import trackstab_exact as ts
from trackstab_exact.cli.common import (Command, RecordTable, add_alpha_options, add_command, add_params_options,
                                        alpha_from_args, params_from_args, print_scaling, print_speed, typed,
                                        velocity_text, with_units)
from trackstab_exact.core.numbers import to_complex_fraction, to_fraction
from trackstab_exact.instability import ALPHA_MAX

COMMAND = Command("flexibility", "ts.flexibility",
                  "equivalent flexibility K(xi, q) by residues (float or certified precision)")
HELP = COMMAND.help


def register(subparsers) -> None:
    ap = add_command(subparsers, COMMAND, __doc__, [
        "--preset case4 --damping 1e-6 --alpha 0.4517 --q 0.05 --digits 30",
        "--preset case3 --damping 0.01 --alpha 0.46 --q-range 0.001 2 2000 --plot K.png --csv K.csv"])
    add_params_options(ap)
    add_alpha_options(ap, help="velocity ratio α")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--q", nargs="+", help="one or more q values (complex as e.g. 0.1-0.01j)")
    g.add_argument("--q-range", nargs=3, metavar=("LO", "HI", "N"), help="N equally spaced real q")
    ap.add_argument("--xi", default="0", help="position ξ (default 0)")
    ap.add_argument("--digits", type=int, help="precision mode: certified significant digits")
    ap.add_argument("--radiation", action="store_true",
                    help="undamped: limit of vanishing positive damping for poles on the real axis")
    ap.add_argument("--maxprec", type=int, default=None, help="cap of the working precision in bits (precision mode)")
    ap.add_argument("--csv", metavar="FILE", help="write q, Re K, Im K as CSV")
    ap.add_argument("--plot", metavar="FILE", help="plot Re K, Im K against q")
    ap.set_defaults(func=run)


def _one_q(s: str):
    """A --q value: exact real (0.05, 1/20, 1e-3) or complex (0.1-0.01j), named in errors."""
    s = s.strip()
    if "j" in s.lower():
        try:
            c = complex(s.replace(" ", ""))
        except ValueError:
            raise ValueError(f"--q: cannot read {s!r} as a complex number (write e.g. 0.1-0.01j)") from None
        return to_complex_fraction(c, "--q")
    to_fraction(s, "--q")  # validates with the option's name
    return s


def _qvalues(args):
    if args.q_range:
        lo, hi = (float(to_fraction(x, "--q-range")) for x in args.q_range[:2])
        try:
            n = int(args.q_range[2])
        except ValueError:
            raise ValueError(f"--q-range: N must be an integer, got {args.q_range[2]!r}") from None
        if hi <= lo or n < 2:
            raise ValueError("--q-range needs LO < HI and N >= 2")
        return np.linspace(lo, hi, n)
    return [_one_q(s) for s in args.q]


def run(args) -> int:
    params, scaling = params_from_args(args)
    alpha = to_fraction(alpha_from_args(args, scaling, show=False), "--alpha")
    if alpha > ALPHA_MAX:
        speed = typed(args, "speed_kmh", "speed_mps")
        source = f"{speed} (α = {args.alpha})" if speed else f"--alpha {args.alpha}"
        raise ValueError(f"{source} is above the supported α ≤ {ALPHA_MAX} (the supported range of "
                         "the analysis)")
    print_scaling(scaling)
    print_speed(args)
    to_fraction(args.xi, "--xi")
    qs = _qvalues(args)
    extra = {} if args.maxprec is None else {"maxprec": args.maxprec}
    if args.digits is None:
        rows = _float_rows(params, alpha, qs, args, extra)
    else:
        rows = _certified_rows(params, qs, args, extra)
    v = velocity_text(alpha, scaling)
    at = f"α = {args.alpha}" + (f" ({v})" if v else "")
    shown = with_units(RecordTable(tuple(rows)), scaling).table_rows()  # q in Hz too, with physical units
    if len(rows) <= 50:
        print(ts.format_table(shown, f"K(ξ={args.xi}, q) for {params} at {at}"))
    else:
        print(f"{len(rows)} values of K(ξ={args.xi}, q) at {at} (use --csv to save them)")
    if args.csv:
        RecordTable(tuple(shown)).write_csv(args.csv)
    if args.plot:
        from trackstab_exact import plotting

        q = np.array([complex(r["q"]).real for r in rows])
        K = np.array([complex(float(r["Re K"]), float(r["Im K"])) for r in rows])
        fig = plotting.plot_flexibility(q, K, title=f"K(0, q), {at}")
        fig.savefig(args.plot, dpi=150)
        print(f"wrote {args.plot}")
    return 0


def _float_rows(params, alpha, qs, args, extra) -> list[dict]:
    """Rows q, Re K, Im K of the float path (all q in one batch)."""
    qa = np.asarray([complex(x) if not isinstance(x, str) else float(to_fraction(x, "--q")) for x in qs],
                    dtype=complex)
    K = ts.flexibility(params, float(alpha), qa if qa.size > 1 else qa[0], float(to_fraction(args.xi, "--xi")),
                       radiation=args.radiation, **extra)
    K = np.atleast_1d(np.asarray(K))
    return [{"q": qv.real if qv.imag == 0 else qv, "Re K": float(kv.real), "Im K": float(kv.imag)}
            for qv, kv in zip(qa, K)]


def _certified_rows(params, qs, args, extra) -> list[dict]:
    """Rows q, Re K, Im K (to --digits) and the ball's radius, one certified evaluation per q."""
    rows = []
    for qv in qs:
        k = ts.flexibility(params, args.alpha, qv, args.xi, digits=args.digits, radiation=args.radiation, **extra)
        qshow = to_fraction(qv, "--q") if isinstance(qv, str) else complex(qv)  # an exact q: exact f too
        rows.append({"q": qshow, "Re K": k.real.str(args.digits, radius=False),
                     "Im K": k.imag.str(args.digits, radius=False),
                     "radius": f"{max(float(k.real.rad()), float(k.imag.rad())):.2e}"})
    return rows
