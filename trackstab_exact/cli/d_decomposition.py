"""``trackstab d-decomposition``: the Green's-function stability verdict at (α, ηM) by
D-decomposition, as :func:`trackstab_exact.d_decomposition` computes it.

Counts the roots of Z(α, q̄) = 1 with Re q̄ > 0 (Eq. 98; Im q < 0, growth e^{iqτ}) from the
winding of the curve Z(α, ±iq) around (1, 0), optionally with a contact spring κc; draws the
D-decomposition diagram (like Figs. 3, 4, 20), finds the stability limit between two α
(:func:`trackstab_exact.green_stability_limit`), or tabulates the growth rate of the critical
root against κc (:func:`trackstab_exact.contact_growth_rates`).  A two-mass oscillator
(``--eta-w --eta-body --kappa-s --eta-d``) may stand in place of the rigid mass: the curve is then
Z_v(α, ±iq) of its apparent mass, and the limit and the growth rates are those of its roots.  With physical units the velocities are also given in m/s and
km/h, the mass may be given in kg (``--mass``), the oscillator in kg, N/m and N s/m
(``--wheel-mass --body-mass --k-s --c-s``) and the contact spring in N/m (``--k-c``).

(The argument-principle verdict of the mass–beam model is :func:`trackstab_exact.stability`.)
"""

from __future__ import annotations

import trackstab_exact as ts
from trackstab_exact.cli.common import (Command, RecordTable, add_alpha_options, add_command, add_contact_options,
                                        add_mass_options, alpha_from_args,
                                        add_params_options, add_vehicle_options, moving_mass_from_args,
                                        params_from_args, print_scaling, velocity_text,
                                        with_units)

COMMAND = Command("d-decomposition", "ts.d_decomposition",
                  "stability verdict at (alpha, eta_M) by D-decomposition (Green's function method)",
                  aliases=("stability",))
HELP = COMMAND.help


def register(subparsers) -> None:
    ap = add_command(subparsers, COMMAND, __doc__, [
        "--preset case3 --damping 0.01 --alpha 0.46369 --eta-M 60 --plot dd.png",
        "--preset case3 --damping 0.01 --alpha 0.46369 --eta-M 60 --kappa-c 94.25049",
        "--preset case4 --damping 1e-6 --alpha 0.4517 --eta-M 60 --limit 0.4518",
        "--preset case3 --damping 0.01 --alpha 0.46369 --eta-M 60 --growth 94.25049 9425.049",
        "--preset case3 --damping 0.1 --alpha 0.7 --eta-w 5 --eta-body 5 --kappa-s 0.5 --eta-d 0.2"])
    add_params_options(ap)
    add_alpha_options(ap, help="velocity ratio α")
    add_mass_options(ap, required=False)
    add_contact_options(ap)
    add_vehicle_options(ap)
    ap.add_argument("--plot", metavar="FILE", help="draw the D-decomposition diagram (whole curve + zoom at (1, 0))")
    ap.add_argument("--csv", metavar="FILE", help="write the sampled curve q, Re Z, Im Z")
    ap.add_argument("--limit", metavar="ALPHA_HI",
                    help="also find the stability limit between --alpha and ALPHA_HI (Green's route; the "
                         "mass, its contact spring or the two-mass oscillator given)")
    ap.add_argument("--growth", nargs="+", metavar="KC",
                    help="tabulate the critical root and its growth rate for these κc (and rigid) of the mass "
                         "or the oscillator's wheel")
    ap.set_defaults(func=run)


def run(args) -> int:
    params, scaling = params_from_args(args)
    print_scaling(scaling)
    alpha_from_args(args, scaling)
    args.eta_M, kappa_c = moving_mass_from_args(args, scaling)  # ηM and κc, or the oscillator and None
    res = ts.d_decomposition(params, args.alpha, args.eta_M, kappa_c=kappa_c)
    print(f"{params}")
    print(with_units(res, scaling))
    v = velocity_text(args.alpha, scaling)
    print("verdict:", ("STABLE" if res.stable else f"UNSTABLE ({res.unstable_roots} roots with Im q < 0)")
          + (f" at α = {args.alpha} ({v})" if v else ""))
    if args.limit:
        lim = ts.green_stability_limit(params, args.eta_M, args.alpha, args.limit, kappa_c=kappa_c)
        print(with_units(lim, scaling))
        print(f"alpha_limit = {lim.alpha_text}  ({lim.digits} digits earned: estimated error {lim.alpha_err:.1e})"
              + (f"; {velocity_text(lim.alpha_text, scaling, max(1, lim.digits))}" if scaling is not None else ""))
    if args.growth:
        # the table's rigid root is seeded from the rigid curve (this curve's when it is rigid)
        q0 = res.closest_q if kappa_c is None else None
        print(with_units(ts.contact_growth_rates(params, args.alpha, args.eta_M, args.growth, q0=q0), scaling))
    if args.csv:
        q, z = res.curve
        RecordTable(tuple({"q": f"{qv:.12g}", "Re_Z": f"{zv.real:.15g}", "Im_Z": f"{zv.imag:.15g}"}
                          for qv, zv in zip(q, z)), ("q", "Re_Z", "Im_Z")).write_csv(args.csv)
    if args.plot:
        _plot(res, args.plot)
    return 0


def _plot(res, path) -> None:
    """The whole D-decomposition curve and its zoom at (1, 0), side by side, into ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from trackstab_exact import plotting

    fig, axs = plt.subplots(1, 2, figsize=(10, 4.6), layout="constrained")
    plotting.plot_d_decomposition(res, axs[0])
    plotting.plot_d_decomposition(res, axs[1], zoom="auto", legend=False,
                                  title=f"near (1, 0): closest distance {res.closest_distance:.3g}")
    fig.savefig(path, dpi=150)
    plt.close(fig)
    print(f"wrote {path}")
