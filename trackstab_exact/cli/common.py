"""Options shared by the subcommands: the parameter set (preset, dimensionless or physical)."""

from __future__ import annotations

import argparse

from trackstab_exact import TrackParams

_DIMLESS = [("mu-s", "mu_s", "μs"), ("mu-b", "mu_b", "μb"), ("kappa-p", "kappa_p", "κp"),
            ("kappa-b", "kappa_b", "κb"), ("eta-s", "eta_s", "ηs"), ("eta-N", "eta_N", "ηN (compression +)"),
            ("eta-p", "eta_p", "ηp"), ("eta-b", "eta_b", "ηb"), ("eta-f", "eta_f", "ηf")]
_PHYS = ["EI", "m", "m_s", "m_b", "k_p", "k_b", "k_f", "k_s", "c_p", "c_b", "c_f", "N"]


def add_params_options(ap: argparse.ArgumentParser) -> None:
    g = ap.add_argument_group("parameters (a preset, dimensionless values, or physical units)")
    g.add_argument("--preset", help=f"named parameter set: {', '.join(TrackParams.preset_names())}")
    for opt, dest, sym in _DIMLESS:
        g.add_argument(f"--{opt}", dest=dest, help=f"{sym} (overrides the preset)")
    g.add_argument("--damping", help="set ηp = ηb = ηf to this value")
    ph = ap.add_argument_group("physical units (SI; all of EI, m, m_s, m_b, k_p, k_b, k_f needed)")
    for name in _PHYS:
        ph.add_argument(f"--{name}", dest=f"phys_{name}", help=f"{name} [SI]")


def params_from_args(args) -> tuple[TrackParams, object]:
    """(params, scaling) where scaling is a PhysicalScaling when physical units were given."""
    phys = {n: getattr(args, f"phys_{n}") for n in _PHYS if getattr(args, f"phys_{n}", None) is not None}
    scaling = None
    if phys:
        missing = [n for n in ("EI", "m", "m_s", "m_b", "k_p", "k_b", "k_f") if n not in phys]
        if missing:
            raise ValueError(f"physical units need {', '.join(missing)} as well")
        scaling = TrackParams.from_physical(**phys)
        P = scaling.params
    elif args.preset:
        P = TrackParams.preset(args.preset)
    else:
        needed = [d for _, d, _ in _DIMLESS[:4] if getattr(args, d) is None]
        if needed:
            raise ValueError("give --preset NAME, the dimensionless parameters "
                             f"(missing: {', '.join('--' + n.replace('_', '-') for n in needed)}), "
                             "or physical units")
        P = TrackParams(**{d: getattr(args, d) for _, d, _ in _DIMLESS[:4]})
    changes = {d: getattr(args, d) for _, d, _ in _DIMLESS if getattr(args, d, None) is not None}
    if changes:
        P = P.with_(**changes)
    if getattr(args, "damping", None) is not None:
        P = P.with_damping(args.damping)
    return P, scaling
