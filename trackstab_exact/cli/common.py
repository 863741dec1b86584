"""What the subcommands share: how a subcommand is registered (its name, the API function it
calls and its aliases), the parameter set (preset, dimensionless or
physical), the moving mass (ηM or kg), the two-mass oscillator (ratios or SI units) and the
contact spring (κc or N/m), velocities in physical units, and error messages in the command
line's own words (the parser and its refusals: :mod:`.parser`; output files: :mod:`.outputs`)."""

from __future__ import annotations

import argparse
import dataclasses
import re
from dataclasses import dataclass
from fractions import Fraction

import mpmath

from trackstab_exact import TrackParams, TwoMassOscillator
from trackstab_exact.cli.outputs import RecordTable, check_output_paths  # noqa: F401 (shared)
from trackstab_exact.cli.parser import (NEGATIVE_NUMBER, Parser, given, refuse_together,  # noqa: F401 (shared)
                                        refuse_without, typed)
from trackstab_exact.core.numbers import real_arg
from trackstab_exact.params import TABLE2_RANGES, short_text

#: (option, argument name, symbol) of the dimensionless parameters
DIMLESS_OPTIONS = [("mu-s", "mu_s", "μs"), ("mu-b", "mu_b", "μb"), ("kappa-p", "kappa_p", "κp"),
            ("kappa-b", "kappa_b", "κb"), ("eta-s", "eta_s", "ηs"), ("eta-N", "eta_N", "ηN (compression +)"),
            ("eta-p", "eta_p", "ηp"), ("eta-b", "eta_b", "ηb"), ("eta-f", "eta_f", "ηf")]
#: the physical inputs of TrackParams.from_physical (option --NAME, argument phys_NAME)
PHYSICAL_OPTIONS = ["EI", "m", "m_s", "m_b", "k_p", "k_b", "k_f", "k_s", "c_p", "c_b", "c_f", "N"]
PHYSICAL_HELP = {"EI": "bending stiffness of the rail [N m²]", "m": "rail mass per length [kg/m]",
              "m_s": "sleeper mass per length [kg/m]", "m_b": "ballast mass per length [kg/m]",
              "k_p": "pad stiffness per length [N/m²]", "k_b": "ballast stiffness per length [N/m²]",
              "k_f": "foundation stiffness per length [N/m²]", "k_s": "ballast shear stiffness [N]",
              "c_p": "pad damping per length [N s/m²]", "c_b": "ballast damping per length [N s/m²]",
              "c_f": "foundation damping per length [N s/m²]", "N": "axial force, compression + [N]"}
_REQUIRED_PHYS = ("EI", "m", "m_s", "m_b", "k_p", "k_b", "k_f")

# ------------------------------------------------------------------------------ subcommands
@dataclass(frozen=True)
class Command:
    """One subcommand: its name (the API's word for what it computes), the public function(s) it
    calls, a one-line help, and the other names it answers to (aliases)."""

    name: str
    api: str
    help: str
    aliases: tuple = ()

    def help_line(self) -> str:
        """The line of ``trackstab --help``: what it computes, the API it calls, its aliases."""
        alias = f"; alias: {', '.join(self.aliases)}" if self.aliases else ""
        return f"{self.help} [{self.api}{alias}]"

    def alias_note(self) -> str:
        """A paragraph for the subcommand's own --help naming its aliases (empty without)."""
        if not self.aliases:
            return ""
        names = " and ".join(f"`trackstab {a}`" for a in self.aliases)
        return (f"\n\n`trackstab {self.name}` calls {self.api}. {names} is an alias of this command: "
                "the same options, the same output.")


def add_command(subparsers, command: Command, description: str, examples: list) -> argparse.ArgumentParser:
    """Add ``command`` (and its aliases) to ``subparsers``: help, description and examples."""
    epilog = "Examples:\n" + "".join(f"  trackstab {command.name} {e}\n" for e in examples) if examples else None
    return subparsers.add_parser(command.name, aliases=list(command.aliases), help=command.help_line(),
                                 description=description + command.alias_note(),
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=epilog)


def add_params_options(ap: argparse.ArgumentParser) -> None:
    g = ap.add_argument_group("parameters (a preset, dimensionless values, or physical units)")
    g.add_argument("--preset", help=f"named parameter set: {', '.join(TrackParams.preset_names())}")
    for opt, dest, sym in DIMLESS_OPTIONS:
        g.add_argument(f"--{opt}", dest=dest, help=f"{sym} (overrides the preset)")
    g.add_argument("--damping", help="set ηp = ηb = ηf to this value")
    ph = ap.add_argument_group("physical units (SI; EI, m, m_s, m_b, k_p, k_b, k_f all needed; "
                               "velocities are then also printed in m/s and km/h)")
    for name in PHYSICAL_OPTIONS:
        ph.add_argument(f"--{name}", dest=f"phys_{name}", metavar=name.upper(), help=PHYSICAL_HELP[name])


def add_mass_options(ap: argparse.ArgumentParser, *, required: bool = True) -> None:
    """``--eta-M`` or, with physical units, ``--mass`` in kg (converted by ηM = Mχ/m)."""
    g = ap.add_mutually_exclusive_group(required=required)
    g.add_argument("--eta-M", dest="eta_M", help="moving-mass ratio ηM = Mχ/m (Eq. 14)")
    g.add_argument("--mass", dest="mass_kg", metavar="KG",
                   help="the moving mass in kg instead of --eta-M (needs physical units)")


def add_contact_options(ap: argparse.ArgumentParser) -> None:
    """``--kappa-c`` or, with physical units, ``--k-c`` in N/m (converted by κc = k_c χ/k_f).

    Both are plain options (not an argparse exclusive group): :func:`kappa_c_from_args`
    refuses them together in one line that names both."""
    g = ap.add_argument_group("contact spring between the mass and the rail (default: rigid contact)")
    g.add_argument("--kappa-c", dest="kappa_c", metavar="KAPPA_C",
                   help="dimensionless contact-spring stiffness κc = k_c χ/k_f")
    g.add_argument("--k-c", dest="k_c_si", metavar="N_PER_M",
                   help="the contact-spring stiffness k_c in N/m instead of --kappa-c (needs physical units)")


#: the two-mass oscillator's options: (option, TwoMassOscillator argument, help); the body mass is
#: ``--eta-body`` since ``--eta-b`` is the ballast damping ηb of the track
VEHICLE_OPTIONS = (("--eta-w", "eta_w", "wheel (unsprung) mass ratio ηw = M_w χ/m"),
                   ("--eta-body", "eta_b", "body (sprung) mass ratio ηb = M_b χ/m (not --eta-b, the ballast "
                                           "damping of the track)"),
                   ("--kappa-s", "kappa_s", "suspension stiffness κs = k_s χ/k_f"),
                   ("--eta-d", "eta_d", "suspension damping ηd = c_s χ/(2√(m k_f))"))
#: the same in SI units: (option, TwoMassOscillator.from_physical argument, metavar, help)
VEHICLE_PHYSICAL_OPTIONS = (("--wheel-mass", "wheel_mass", "KG", "wheel (unsprung) mass M_w in kg"),
                            ("--body-mass", "body_mass", "KG", "body (sprung) mass M_b in kg"),
                            ("--k-s", "k_s", "N_PER_M", "suspension stiffness k_s in N/m (not --k_s, the "
                                                        "ballast shear stiffness of the track)"),
                            ("--c-s", "c_s", "N_S_PER_M", "suspension damping c_s in N s/m"))
#: the options of one set, named for the messages
_VEHICLE_SET = " ".join(o for o, _, _ in VEHICLE_OPTIONS)
_VEHICLE_PHYSICAL_SET = " ".join(o for o, *_ in VEHICLE_PHYSICAL_OPTIONS)


def add_vehicle_options(ap: argparse.ArgumentParser) -> None:
    """The two-mass oscillator in place of the rigid mass: ``--eta-w --eta-body --kappa-s --eta-d``
    or, with physical units, ``--wheel-mass --body-mass --k-s --c-s`` (kg, N/m, N s/m).

    Its contact is that of :func:`add_contact_options` (``--kappa-c`` / ``--k-c``).  The options
    are plain ones: :func:`vehicle_from_args` refuses an incomplete set and the conflicts in one
    line that names the options.
    """
    g = ap.add_argument_group(
        "two-mass oscillator instead of the rigid mass (a wheel in contact, a body on a primary "
        f"suspension; all four of {_VEHICLE_SET}, or with physical units all four of "
        f"{_VEHICLE_PHYSICAL_SET}; --kappa-c or --k-c for its contact)")
    for opt, name, text in VEHICLE_OPTIONS:
        g.add_argument(opt, dest=f"vehicle_{name}", metavar=name.upper(), help=text)
    for opt, name, metavar, text in VEHICLE_PHYSICAL_OPTIONS:
        g.add_argument(opt, dest=f"vehicle_{name}", metavar=metavar, help=text)


def vehicle_options_given(args) -> list[str]:
    """The oscillator options (:func:`add_vehicle_options`) given on the command line, in order."""
    every = [(o, n) for o, n, _ in VEHICLE_OPTIONS] + [(o, n) for o, n, *_ in VEHICLE_PHYSICAL_OPTIONS]
    return [o for o, n in every if getattr(args, f"vehicle_{n}", None) is not None]


def vehicle_from_args(args, scaling) -> TwoMassOscillator | None:
    """The two-mass oscillator of the command line, printed; None when none of its options is given.

    Parameters
    ----------
    args : argparse.Namespace
        With the options of :func:`add_vehicle_options` and :func:`add_contact_options` (and of
        :func:`add_mass_options` when the subcommand has them).
    scaling : PhysicalScaling or None
        From :func:`params_from_args`: needed for the SI options, and with it the oscillator is
        also printed in kg, N/m and N s/m.

    Returns
    -------
    TwoMassOscillator or None
        Exactly the ratios given (``--eta-w …``), or ``TwoMassOscillator.from_physical`` of the SI
        values (``--wheel-mass …``), on the contact of ``--kappa-c`` / ``--k-c``.

    Raises
    ------
    ValueError
        In one line naming the options: the oscillator with ``--eta-M`` or ``--mass``, ratios
        together with SI values, an incomplete set, SI values without physical units, a value
        that is not a number of the right sign (and what :func:`kappa_c_from_args` refuses).
    """
    given = vehicle_options_given(args)
    if not given:
        return None
    masses = [f"{o} {getattr(args, d)}" for o, d in (("--eta-M", "eta_M"), ("--mass", "mass_kg"))
              if getattr(args, d, None) is not None]
    if masses:
        raise ValueError(f"{' and '.join(masses)} and the two-mass oscillator ({', '.join(given)}) exclude each "
                         "other: give the rigid mass or the oscillator")
    ratios = [o for o in given if o in _VEHICLE_SET.split()]
    si = [o for o in given if o not in ratios]
    if ratios and si:
        raise ValueError(f"{', '.join(ratios)} and {', '.join(si)} exclude each other: give the two-mass "
                         f"oscillator as ratios ({_VEHICLE_SET}) or in SI units ({_VEHICLE_PHYSICAL_SET})")
    options = VEHICLE_OPTIONS if ratios else [(o, n, t) for o, n, _, t in VEHICLE_PHYSICAL_OPTIONS]
    missing = [o for o, _, _ in options if o not in given]
    if missing:
        track = {"--eta-body": ("eta_b", "--eta-b is the ballast damping ηb of the track"),
                 "--k-s": ("phys_k_s", "--k_s is the ballast shear stiffness of the track")}
        notes = [track[o][1] for o in missing if o in track and getattr(args, track[o][0], None) is not None]
        raise ValueError(f"the two-mass oscillator needs {', '.join(missing)} as well (given: {', '.join(given)})"
                         + (f"; {'; '.join(notes)}" if notes else ""))
    if si and scaling is None:
        raise ValueError(f"{', '.join(si)} need physical units (--EI --m ... --k_f): the ratios use χ = "
                         f"(k_f/4EI)^(1/4), m and k_f; with dimensionless parameters give {_VEHICLE_SET}")
    args._vehicle_si = bool(si)  # the oscillator's names in error messages (cli.main)
    values = {}
    for opt, name, *_ in options:
        text = getattr(args, f"vehicle_{name}")
        sign = {"nonnegative": True} if name in ("eta_d", "c_s") else {"positive": True}
        real_arg(text, opt, **sign)  # refused in the option's words
        values[name] = text
    kappa_c = kappa_c_from_args(args, scaling)
    if ratios:
        vehicle = TwoMassOscillator(**values, kappa_c=kappa_c)
    else:
        vehicle = TwoMassOscillator.from_physical(scaling, **values, k_c=getattr(args, "k_c_si", None))
        if getattr(args, "kappa_c", None) is not None:  # the contact given as a ratio
            vehicle = dataclasses.replace(vehicle, kappa_c=args.kappa_c)
    print(f"vehicle: {vehicle.describe()}")
    if scaling is not None:
        print(f"vehicle in physical units: {physical_text(vehicle, scaling)}")
    return vehicle


def physical_text(vehicle, scaling) -> str:
    """The oscillator's masses, suspension and contact in kg, N/m and N s/m (10 digits)."""
    pv = {k: None if v is None else f"{float(v):.10g}" for k, v in vehicle.physical_values(scaling).items()}
    k_c = "rigid contact" if pv["k_c"] is None else f"contact k_c = {pv['k_c']} N/m"
    return (f"wheel M_w = {pv['wheel_mass']} kg, body M_b = {pv['body_mass']} kg, k_s = {pv['k_s']} N/m, "
            f"c_s = {pv['c_s']} N s/m, {k_c}")


def moving_mass_from_args(args, scaling) -> tuple:
    """What moves on the track: ``(vehicle, None)`` for the two-mass oscillator, ``(ηM, κc)`` for
    the rigid mass (:func:`vehicle_from_args`, :func:`eta_M_from_args`, :func:`kappa_c_from_args`).

    Returns
    -------
    (TwoMassOscillator, None) or (str, str or None)
        The first element is what the API takes as ``eta_M``, the second its ``kappa_c``.

    Raises
    ------
    ValueError
        Neither a mass (``--eta-M``, ``--mass``) nor the oscillator, or what the three readers
        refuse (one line naming the options).
    """
    vehicle = vehicle_from_args(args, scaling)
    if vehicle is not None:
        return vehicle, None
    if getattr(args, "eta_M", None) is None and getattr(args, "mass_kg", None) is None:
        raise ValueError(f"give the moving mass: --eta-M ETA_M (or --mass KG with physical units), or the "
                         f"two-mass oscillator {_VEHICLE_SET} (or {_VEHICLE_PHYSICAL_SET})")
    return eta_M_from_args(args, scaling), kappa_c_from_args(args, scaling)


def params_from_args(args) -> tuple[TrackParams, object]:
    """(params, scaling) where scaling is a PhysicalScaling when physical units were given."""
    phys = {n: getattr(args, f"phys_{n}") for n in PHYSICAL_OPTIONS if getattr(args, f"phys_{n}", None) is not None}
    scaling = None
    changes = {d: getattr(args, d) for _, d, _ in DIMLESS_OPTIONS if getattr(args, d, None) is not None}
    if getattr(args, "damping", None) is not None:
        real_arg(args.damping, "--damping", nonnegative=True)  # refused in the option's words
        mixup = "eta_b" in changes and vehicle_options_given(args) and not given(args, "vehicle_eta_b")
        if not mixup:  # (--eta-b for the oscillator's --eta-body: vehicle_from_args says so)
            refuse_together(args, "damping", ("eta_p", "eta_b", "eta_f"),
                            "--damping sets ηp = ηb = ηf; give --damping, or --eta-p, --eta-b and --eta-f")
    if phys:
        if getattr(args, "preset", None):
            raise ValueError(f"--preset {args.preset} and physical units (--{', --'.join(phys)}) exclude "
                             "each other: give one parameter set")
        clash = [d for d in changes if d not in ("eta_p", "eta_b", "eta_f")]
        if clash:
            raise ValueError(f"--{', --'.join(d.replace('_', '-') for d in clash)} and physical units exclude "
                             "each other: the ratios follow from EI, m, m_s, m_b, k_p, k_b, k_f, k_s, N "
                             "(give --N for an axial force, --k_s for ballast shear)")
        damp_phys = [n for n in ("c_p", "c_b", "c_f") if n in phys]
        if damp_phys and (changes or getattr(args, "damping", None) is not None):
            raise ValueError(f"--{', --'.join(damp_phys)} and dimensionless damping (--damping, --eta-p/b/f) "
                             "exclude each other: give the damping one way")
        missing = [n for n in _REQUIRED_PHYS if n not in phys]
        if missing:
            raise ValueError(f"physical units need --{', --'.join(missing)} as well")
        scaling = TrackParams.from_physical(**phys)
        P = scaling.params
    elif getattr(args, "preset", None):
        P = TrackParams.preset(args.preset)
    else:
        needed = [d for _, d, _ in DIMLESS_OPTIONS[:4] if getattr(args, d) is None]
        if needed:
            raise ValueError("give --preset NAME, the dimensionless parameters "
                             f"(missing: {', '.join('--' + n.replace('_', '-') for n in needed)}), "
                             "or physical units")
        P = TrackParams(**{d: getattr(args, d) for _, d, _ in DIMLESS_OPTIONS[:4]})
    if changes:
        P = P.with_(**changes)
    if getattr(args, "damping", None) is not None:
        P = P.with_damping(args.damping)
    args._scaling = scaling  # for error messages in physical units (cli.main)
    check_table2(P, args)
    return P, scaling


#: a track ratio further than this factor outside Table 2's admissible range is refused
TABLE2_FACTOR = 1000


def check_table2(params, args) -> None:
    """Refuse a ratio μs, μb, κp, κb, ηs more than :data:`TABLE2_FACTOR` times outside the paper's
    admissible range (``TABLE2_RANGES``): no result has been checked there (``critical-velocities
    --mu-s 1e300`` ran half a minute and answered without a word)."""
    for name, (lo, hi) in TABLE2_RANGES.items():
        v = getattr(params, name)
        if v > hi * TABLE2_FACTOR or (lo > 0 and v < lo / TABLE2_FACTOR):
            where = typed(args, name) or f"{_SYMBOL[name]} = {short_text(v)} (from the physical units)"
            raise ValueError(f"{where} is more than {TABLE2_FACTOR} times outside Table 2's admissible range "
                             f"[{short_text(lo)}, {short_text(hi)}] of {_SYMBOL[name]}: not supported")


_SYMBOL = {d: sym for _, d, sym in DIMLESS_OPTIONS}


def check_eta_M(args, eta_M, dest: str = "eta_M") -> None:
    """Refuse a mass ratio outside the instability analysis' supported ``ETA_M_RANGE`` in one
    line naming the option it came from (``--eta-M``, argument name ``dest``, or ``--mass`` with
    the ηM it gives)."""
    from trackstab_exact.instability.settings import ETA_M_RANGE

    lo, hi = ETA_M_RANGE
    e = real_arg(eta_M, "--eta-M", positive=True)
    if not lo <= e <= hi:
        source = (f"{typed(args, 'mass_kg')} (ηM = {short_text(e)})" if given(args, "mass_kg")
                  else f"{(given(args, dest) or ['--eta-M'])[0]} {eta_M}")
        raise ValueError(f"{source} is outside the supported range of the mass ratio ηM (eta_M): "
                         f"[{float(lo):g}, {float(hi):g}]")


def eta_M_from_args(args, scaling) -> str:
    """ηM from ``--eta-M`` or from ``--mass`` (printing the conversion)."""
    if getattr(args, "mass_kg", None) is None:
        return args.eta_M
    if scaling is None:
        raise ValueError("--mass KG needs physical units (--EI --m ... --k_f): ηM = Mχ/m uses the rail mass "
                         "m and χ = (k_f/4EI)^(1/4); with dimensionless parameters give --eta-M")
    eta = scaling.eta_M_of_mass(args.mass_kg)
    text = mpmath.nstr(eta, 15)
    m = dict(scaling.inputs)["m"]
    print(f"moving mass M = {args.mass_kg} kg → ηM = M·χ/m = {args.mass_kg} × {mpmath.nstr(scaling.chi, 10)} 1/m "
          f"/ {short_text(m)} kg/m = {mpmath.nstr(eta, 10)}")
    return text


def kappa_c_from_args(args, scaling) -> str | None:
    """κc from ``--kappa-c`` or from ``--k-c`` (N/m, printing the conversion); None: rigid contact.

    Parameters
    ----------
    args : argparse.Namespace
        With the options of :func:`add_contact_options`.
    scaling : PhysicalScaling or None
        From :func:`params_from_args`; with it the spring is also printed in N/m.

    Returns
    -------
    str or None
        κc as text (what the API reads exactly), or None without a contact spring.

    Raises
    ------
    ValueError
        ``--kappa-c`` together with ``--k-c``, or ``--k-c`` without physical units (one line
        naming the options).
    """
    kappa_c, k_si = getattr(args, "kappa_c", None), getattr(args, "k_c_si", None)
    if kappa_c is not None and k_si is not None:
        raise ValueError(f"--kappa-c {kappa_c} and --k-c {k_si} exclude each other: give the contact spring "
                         "once (κc = k_c·χ/k_f)")
    if k_si is None:
        if kappa_c is not None:
            real_arg(kappa_c, "--kappa-c", positive=True)  # refused in the option's words
        if kappa_c is not None and scaling is not None:
            k_c = mpmath.nstr(scaling.k_c_of(kappa_c), 10)
            print(f"contact spring κc = {kappa_c} → k_c = κc·k_f/χ = {k_c} N/m")
        return kappa_c
    if scaling is None:
        raise ValueError("--k-c N_PER_M needs physical units (--EI --m ... --k_f): κc = k_c·χ/k_f uses "
                         "χ = (k_f/4EI)^(1/4) and k_f; with dimensionless parameters give --kappa-c")
    real_arg(k_si, "--k-c", positive=True)  # refused in the option's words
    kappa = scaling.kappa_c_of(k_si)
    k_f = dict(scaling.inputs)["k_f"]
    print(f"contact spring k_c = {k_si} N/m → κc = k_c·χ/k_f = {k_si} × {mpmath.nstr(scaling.chi, 10)} 1/m "
          f"/ {short_text(k_f)} N/m² = {mpmath.nstr(kappa, 10)}")
    return mpmath.nstr(kappa, 15)


def contact_text(kappa_c) -> str:
    """``"contact spring κc = K"`` for a spring, ``""`` for the rigid contact (None)."""
    return "" if kappa_c is None else f"contact spring κc = {kappa_c}"


def add_contact_column(rows: list, kappa_c) -> list:
    """Rows (dicts) with a last column ``kappa_c`` (the text given) when there is a spring; the
    rows themselves for the rigid contact (None)."""
    return add_column(rows, "kappa_c", kappa_c)


def add_column(rows: list, name: str, value) -> list:
    """Rows (dicts) with a last column ``name`` holding ``value``; the rows themselves when
    ``value`` is None (e.g. ``vehicle``: the oscillator's ``describe()`` text)."""
    if value is None:
        return rows
    return [None if r is None else {**r, name: value} for r in rows]


def velocity_text(alpha, scaling, digits: int = 10) -> str:
    """``"v = … m/s = … km/h"`` for a velocity ratio (empty without physical units)."""
    if scaling is None:
        return ""
    if isinstance(alpha, str) and alpha.strip().lower() in ("inf", "nan"):
        return ""
    a = Fraction(str(alpha)) if not isinstance(alpha, (Fraction, mpmath.mpf)) else alpha
    with mpmath.workdps(30):
        am = mpmath.mpf(a.numerator) / a.denominator if isinstance(a, Fraction) else a
        v = am * scaling.v_ref
        return f"v = {mpmath.nstr(v, digits)} m/s = {mpmath.nstr(v * mpmath.mpf('3.6'), digits)} km/h"


def with_units(result, scaling):
    """The result itself, or its physical view (v in m/s and km/h next to α) with physical units."""
    if scaling is None:
        return result
    try:
        return result.to_physical(scaling)
    except ValueError:  # no α column in this result
        return result


def print_scaling(scaling) -> None:
    if scaling is not None:
        print(f"physical units: v_ref = {mpmath.nstr(scaling.v_ref, 12)} m/s "
              f"({mpmath.nstr(scaling.v_ref * mpmath.mpf('3.6'), 12)} km/h), "
              f"chi = {mpmath.nstr(scaling.chi, 12)} 1/m; v = α·v_ref")


def one_line(text: str) -> str:
    """A message on one line (its lines joined by spaces)."""
    return " ".join(line.strip() for line in str(text).splitlines() if line.strip())


def library_error_text(exc: Exception, args) -> str:
    """The one-line message of an error the library raised (not a ValueError: that is an
    argument error), in the command line's words: an incomplete result names
    ``--allow-incomplete`` where the subcommand has it; a missing extra, what to install."""
    import trackstab_exact as ts

    text = cli_message(str(exc), getattr(args, "_scaling", None), getattr(args, "_vehicle_si", None))
    if isinstance(exc, ts.IncompleteResultError):
        hint = ("--allow-incomplete prints the result marked complete=False" if hasattr(args, "allow_incomplete")
                else "the result is not printed")
        text = re.sub(r";?\s*pass strict=False to get the result marked incomplete", "", text) + f"; {hint}"
    elif not isinstance(exc, ImportError):
        text = f"{type(exc).__name__}: {text}"
    return one_line(text)


# ------------------------------------------------------------------------------ messages
_CLI_WORDS = [
    (r"params\.with_damping\(small\)", "--damping SMALL (e.g. --damping 1e-6)"),
    (r"params\.with_damping\(eta\)", "--damping ETA"),
    (r"params\.with_damping\([^)]*\)", "--damping ETA"),
    (r"with_damping\([^)]*\)", "--damping ETA"),
    (r"params\.undamped_copy\(\)", "no damping options"),
    (r"radiation=True", "--radiation"),
    (r"\bor give damping\b", "or give --damping ETA"),
    (r"\braise maxprec\b", "raise --maxprec"),
    (r"\buse eta_N <", "use --eta-N <"),
    (r"\buse dtau ≤", "use --dtau ≤"),
    (r"\buse dq ≤", "use --dq ≤"),
    (r"\buse q_max ≥", "use --q-max ≥"),
    (r"\(or a larger a\)", "(or a larger --a)"),
    (r"\buse d_decomposition\(\.\.\.\) for a verdict", "use trackstab d-decomposition for a verdict"),
    (r"\buse RigidMass\(eta_w \+ eta_b\) \(same kappa_c\)",
     "use the rigid mass ηw + ηb (--eta-M, or --mass in kg) on the same contact"),
]
#: the oscillator's argument names in its messages → (ratio option, SI option); ``eta_b`` is left
#: alone (in the track's messages it is the ballast damping)
_VEHICLE_WORDS = {n: (o, so) for (o, n, _), (so, *_) in zip(VEHICLE_OPTIONS, VEHICLE_PHYSICAL_OPTIONS)
                  if n != "eta_b"}
_CLI_NAMES = {"eta_M": "--eta-M", "eta_N": "--eta-N", "eta_s": "--eta-s", "eta_p": "--eta-p", "eta_b": "--eta-b",
              "eta_f": "--eta-f", "mu_s": "--mu-s", "mu_b": "--mu-b", "kappa_p": "--kappa-p",
              "kappa_b": "--kappa-b", "kappa_c": "--kappa-c", "tau_max": "--tau-max", "q_max": "--q-max",
              "dtau": "--dtau", "eta_max": "--eta-max", "eta_M_max": "--eta-max", "alpha_range": "--alpha",
              "alpha": "--alpha", "xi": "--xi", "dq": "--dq"}


def cli_message(text: str, scaling=None, vehicle_si=None) -> str:
    """An API error message in the command line's words (options instead of argument names).

    Parameters
    ----------
    text : str
        The message.
    scaling : PhysicalScaling or None
        With it a bound on ηN is also given in N, and a damping hint names the physical damping
        options (``--c_p, --c_b, --c_f``) before ``--damping``.
    vehicle_si : bool or None
        None without the two-mass oscillator; else whether it was given in SI units: its
        arguments (``eta_w``, ``kappa_s``, ``eta_d``) are then named ``--wheel-mass``, ``--k-s``,
        ``--c-s``, and ``--eta-w``, ``--kappa-s``, ``--eta-d`` otherwise.
    """
    for pat, rep in _CLI_WORDS:
        if scaling is not None and rep.startswith("--damping"):  # the track given in SI units
            rep = f"--c_p, --c_b, --c_f (N s/m²) or {rep}"
        text = re.sub(pat, rep, text)
    if vehicle_si is not None:
        text = re.sub(rf"(?<![\w\-])({'|'.join(_VEHICLE_WORDS)})\b",
                      lambda m: _VEHICLE_WORDS[m.group(1)][bool(vehicle_si)], text)
    # "eta_M: cannot read 'abc' as a real number" → "--eta-M: cannot read …" (the option named)
    names = "|".join(sorted(map(re.escape, _CLI_NAMES), key=len, reverse=True))
    text = re.sub(rf"(?<![\w\-]){'(' + names + ')'}(?=(\[\d\])?:)", lambda m: _CLI_NAMES[m.group(1)], text)
    if scaling is not None and "ηN,cr = " in text:
        m = re.search(r"ηN,cr = ([0-9.eE+-]+)", text)
        if m:
            ncr = scaling.axial_force_of(m.group(1))
            text += f" (in physical units: N < {mpmath.nstr(ncr, 6)} N)"
    return text


# ------------------------------------------------------------------------------ velocity or speed
#: the speed options: (option, argument name, unit, the PhysicalScaling method giving α)
SPEED_OPTIONS = (("--speed-kmh", "speed_kmh", "km/h", "alpha_of_kmh"), ("--speed-mps", "speed_mps", "m/s", "alpha_of"))


def add_alpha_options(ap: argparse.ArgumentParser, *, pair: bool = False, default=None, help: str) -> None:
    """``--alpha`` (one value, or ``LO HI`` with ``pair``) and, with physical units, the speed in
    its stead: ``--speed-kmh`` or ``--speed-mps`` (converted by :func:`alpha_from_args`).

    The three are plain options (``--alpha`` keeps ``default``; a single α without a default is
    required by :func:`alpha_from_args`): it refuses them together in one line naming them."""
    shape = {"nargs": 2} if pair else {}
    ap.add_argument("--alpha", default=default, metavar=("LO", "HI") if pair else None, help=help, **shape)
    what = "the speed range" if pair else "the speed"
    for opt, dest, unit, _ in SPEED_OPTIONS:
        metavar = (f"{dest[6:].upper()}_LO", f"{dest[6:].upper()}_HI") if pair else dest[6:].upper()
        ap.add_argument(opt, dest=dest, metavar=metavar, default=None, **shape,
                        help=f"{what} in {unit} instead of --alpha (needs physical units; α = v/v_ref)")


def alpha_from_args(args, scaling, *, show: bool = True):
    """α from ``--alpha``, or from ``--speed-kmh`` / ``--speed-mps`` (:func:`add_alpha_options`):
    ``args.alpha`` is set to the α text(s) and the conversion is printed (with ``show``; else kept
    for :func:`print_speed`).

    Returns
    -------
    str or list of str
        ``args.alpha``: α as text (15 digits from a speed), a list ``[LO, HI]`` for a range.

    Raises
    ------
    ValueError
        In one line naming the options: a speed option together with a typed ``--alpha``,
        ``--speed-kmh`` with ``--speed-mps``, a speed option without physical units, a speed that
        is not a number ≥ 0, or no velocity at all where ``--alpha`` has no default.
    """
    args._speed_line = None
    speeds = [(o, d, u, f) for o, d, u, f in SPEED_OPTIONS if getattr(args, d, None) is not None]
    if not speeds:
        if getattr(args, "alpha", None) is None:
            raise ValueError("give the velocity: --alpha ALPHA, or with physical units --speed-kmh KMH or "
                             "--speed-mps MPS")
        return args.alpha
    shown = lambda d: typed(args, d) or f"--{d.replace('_', '-')}"  # noqa: E731
    if len(speeds) > 1:
        raise ValueError(f"{shown(speeds[0][1])} and {shown(speeds[1][1])} exclude each other: give the speed once, "
                         "in km/h or in m/s")
    opt, dest, unit, method = speeds[0]
    if given(args, "alpha"):
        raise ValueError(f"{typed(args, 'alpha')} and {shown(dest)} exclude each other: give the velocity once, "
                         "as the ratio α or as the speed")
    if scaling is None:
        raise ValueError(f"{shown(dest)} needs physical units (--EI --m ... --k_f): α = v/v_ref uses "
                         "v_ref = (4 k_f EI/m²)^(1/4); with dimensionless parameters give --alpha")
    values = getattr(args, dest)
    texts = values if isinstance(values, list) else [values]
    alphas, other = [], []
    for text in texts:
        real_arg(text, opt, nonnegative=True)  # refused in the option's words
        alpha = getattr(scaling, method)(text)
        if isinstance(alpha, Fraction):  # an exact scale
            alpha = mpmath.mpf(alpha.numerator) / alpha.denominator
        alphas.append(mpmath.nstr(alpha, 15))
        v = scaling.velocity_kmh(alpha) if unit == "m/s" else scaling.velocity_mps(alpha)  # the other unit
        other.append(mpmath.nstr(v if not isinstance(v, Fraction) else mpmath.mpf(v.numerator) / v.denominator, 10))
    other_unit = "km/h" if unit == "m/s" else "m/s"
    if isinstance(values, list):
        args._speed_line = (f"speed range [{', '.join(texts)}] {unit} = [{', '.join(other)}] {other_unit} → "
                            f"α = v/v_ref ∈ [{', '.join(alphas)}]")
        args.alpha = alphas
    else:
        args._speed_line = f"speed {texts[0]} {unit} = {other[0]} {other_unit} → α = v/v_ref = {alphas[0]}"
        args.alpha = alphas[0]
    if show:
        print_speed(args)
    return args.alpha


def print_speed(args) -> None:
    """The conversion of ``--speed-kmh`` / ``--speed-mps`` (:func:`alpha_from_args`), if given."""
    if getattr(args, "_speed_line", None):
        print(args._speed_line)
