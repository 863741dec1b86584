"""The physical columns of result tables: which dimensionless column has which unit, and the one
conversion of rows into physical units (:func:`physical_records`), with the scales of
:class:`~trackstab_exact.scaling.PhysicalScaling` (:meth:`trackstab_exact.results.TableMixin.to_physical`)."""

from __future__ import annotations

import re
from fractions import Fraction

import flint
import mpmath
import numpy as np

from trackstab_exact.core.numbers import is_terminating, to_fraction
from trackstab_exact.records import LOG10_2, numeric_cell
from trackstab_exact.scaling import PhysicalScaling, velocity_conversions

__all__ = ["PHYSICAL_COLUMNS", "LOADED_QUANTITIES", "v_ref_of", "conversions_of", "physical_records"]


#: The dimensionless columns with a physical unit: column → (name of the physical column without
#: its unit, quantity of :meth:`~trackstab_exact.scaling.PhysicalScaling.unit_conversions`).
PHYSICAL_COLUMNS = {
    **{a: (a.replace("alpha", "speed"), "speed")
       for a in ("alpha", "alpha_lo", "alpha_hi", "alpha_min", "alpha_max", "start_alpha", "end_alpha",
                 "alpha_limit", "alpha_cr", "alpha_active")},
    "eta_M": ("mass", "mass"), "eta_M_min": ("mass_min", "mass"),
    "kappa_c": ("k_c", "stiffness"),
    "q": ("f", "frequency"), "closest_q": ("closest_f", "frequency"), "Re q_M": ("f_M", "frequency"),
    "Re_qM": ("f_M", "frequency"), "omega_1": ("f_1", "frequency"), "omega_2": ("f_2", "frequency"),
    "omega_3": ("f_3", "frequency"),
    "growth_rate": ("growth_rate", "rate"),
    "p": ("wavelength", "wavelength"),
    "tau": ("t", "time"),
    "xi": ("x", "length"), "xi_max": ("x_max", "length"), "xi_min": ("x_min", "length"), "x": ("x", "length"),
    **{w: (w, "deflection") for w in ("w", "z", "u_s", "u_b", "w_max", "w_min", "w_active")},
    "contact_force": ("contact_force", "force"),
}

#: the quantities that need the load P
LOADED_QUANTITIES = ("deflection", "force")


def v_ref_of(v_ref):
    """The reference speed in m/s (an mpf) of a PhysicalScaling or of a number > 0."""
    if isinstance(v_ref, PhysicalScaling):
        return v_ref.v_ref
    f = to_fraction(v_ref, "v_ref")
    if f <= 0:
        raise ValueError(f"v_ref must be > 0 m/s, got {float(f)}")
    with mpmath.workdps(40):
        return mpmath.mpf(f.numerator) / f.denominator


def conversions_of(scaling) -> dict:
    """The unit conversions of a PhysicalScaling (without a load), or of a bare v_ref (speeds)."""
    if isinstance(scaling, PhysicalScaling):
        return scaling.unit_conversions()
    return velocity_conversions(v_ref_of(scaling))


def _text_digits(v: str) -> int:
    m = re.sub(r"[eE].*$", "", v.strip())
    return max(1, min(15, len(re.sub(r"[^0-9]", "", m).lstrip("0")) or 1))


def _short_decimal(f: Fraction) -> bool:
    """True for a Fraction whose decimal expansion ends within 15 significant digits."""
    if not is_terminating(f):
        return False
    k = 0
    while (f * 10 ** k).denominator != 1:
        k += 1
    return len(str(abs(f.numerator * 10 ** k // f.denominator)).rstrip("0")) <= 15


def _physical_cell(value, conv, exact=None):
    """The physical cell of one displayed value (``conv``: a UnitConversion).

    A float gives a float; an exact value (int, Fraction) with an exact factor gives a Fraction
    when its decimal expansion ends within 15 digits; otherwise a decimal text: a computed value
    shown rounded (a decimal string of d digits) to d − 1 digits (the rounding must not show), or
    to d digits when ``exact``, the value behind the text, is known; an mpf to its digits (at most
    15); an exact value to 15 digits.  Text that is not a number ("rigid") passes through; a
    missing or non-real value gives "".
    """
    kind, x, _ = numeric_cell(value)
    if kind is None:
        return value if isinstance(value, str) else ""
    if kind not in ("real", "int"):
        return ""
    f, inv = conv.factor, conv.inverse
    if isinstance(f, (int, np.integer)) and not isinstance(f, bool):
        f = Fraction(int(f))
    if isinstance(value, (float, np.floating)) and exact is None:
        with np.errstate(divide="ignore", invalid="ignore"):
            return float(f) / x if inv else x * float(f)
    src = value if exact is None else exact
    if isinstance(src, (int, np.integer, Fraction)) and isinstance(f, Fraction):
        src = Fraction(int(src)) if isinstance(src, (int, np.integer)) else src
        if inv and src == 0:
            return ""
        out = f / src if inv else src * f
        if isinstance(value, (float, np.floating)):
            return float(out)
        if _short_decimal(out):
            return out
    if isinstance(value, str):
        d = _text_digits(value) if exact is not None else max(1, _text_digits(value) - 1)
    elif isinstance(value, mpmath.mpf):
        d = min(15, max(1, int(value.context.prec * LOG10_2)))
    else:
        d = 15
    with mpmath.workdps(max(30, d + 10)):
        if isinstance(src, Fraction):
            a = mpmath.mpf(src.numerator) / src.denominator
        elif isinstance(src, flint.arb):
            a = mpmath.mpf(src.mid().str(40, radius=False))
        elif isinstance(src, (str, mpmath.mpf)):
            a = mpmath.mpf(src)
        else:
            a = mpmath.mpf(float(src))
        if not mpmath.isfinite(a) or (inv and a == 0):
            return ""
        fm = mpmath.mpf(f.numerator) / f.denominator if isinstance(f, Fraction) else f
        out = fm / a if inv else a * fm
        if isinstance(value, (float, np.floating)):
            return float(out)
        return mpmath.nstr(out, d)


def physical_records(rows: list, conversions: dict, exact=None) -> list:
    """Records with the physical columns after their dimensionless ones: the one conversion of
    every ``to_physical``.

    Parameters
    ----------
    rows : list of dict or None
        Records; a ``None`` row (the elided middle of a long table) passes through.
    conversions : dict
        quantity → tuple of :class:`~trackstab_exact.scaling.UnitConversion`
        (:meth:`~trackstab_exact.scaling.PhysicalScaling.unit_conversions`,
        :func:`~trackstab_exact.scaling.velocity_conversions`); a column whose quantity is not
        in it (a deflection without a load) is left alone.
    exact : dict, list of dict or None
        The exact value behind a rounded cell: column → value for every row, or one such dict
        per row.

    Returns
    -------
    list of dict
        After each column of :data:`PHYSICAL_COLUMNS`, one column per conversion, named
        ``<name>_<unit>`` (``alpha`` → ``speed_mps``, ``speed_kmh``; ``tau`` → ``t_s``).

    Examples
    --------
    >>> from fractions import Fraction
    >>> from trackstab_exact.scaling import velocity_conversions
    >>> physical_records([{"alpha": 0.5, "N": 2}], velocity_conversions(Fraction(800)))
    [{'alpha': 0.5, 'speed_mps': 400.0, 'speed_kmh': 1440.0, 'N': 2}]
    """
    per_row = isinstance(exact, (list, tuple))
    out = []
    for i, r in enumerate(rows):
        if r is None:
            out.append(None)
            continue
        ex = (exact[i] or {}) if per_row else (exact or {})
        row = {}
        for k, v in r.items():
            row[k] = v
            spec = PHYSICAL_COLUMNS.get(k)
            if spec is None or spec[1] not in conversions:
                continue
            for conv in conversions[spec[1]]:
                row[f"{spec[0]}_{conv.suffix}"] = _physical_cell(v, conv, ex.get(k))
        out.append(row)
    return out
