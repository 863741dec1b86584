"""Shared behaviour of result objects: print, convert (records, pandas, CSV), give physical units.

A result class (a frozen dataclass) mixes in :class:`TableMixin` and implements
``table_rows() -> list[dict]``: one dict per row as printed, with the values as exact as the
result holds them (str decimals of certified digits, int, float, Fraction, mpf).  The mixin gives

* ``print(result)`` — an aligned table; long results print like pandas (the first and last
  rows and a count), so a series of 200,000 steps prints in a dozen lines;
* ``to_records()`` — the rows with **numbers**: every numeric column as Python float (int, bool,
  complex where the values are such; NaN where a value is missing) and, where a value carries
  more digits than a float holds (a 30-digit critical velocity), the exact decimal as an extra
  string column ``<name>_exact`` right after it (:func:`numeric_records`), so that
  ``rec["alpha_lo"] * 2`` is arithmetic;
* ``to_frame()`` — a pandas DataFrame of the same columns (float64, int64, bool, complex128 and
  the ``<name>_exact`` string columns);
* ``to_csv(path)`` — CSV with decimals (``0.6``), never fractions (``3/5``), floats at full
  round-trip precision, exact values with all their digits;
* ``to_physical(scaling, load=None)`` — a :class:`~trackstab_exact.physical_view.PhysicalView`
  whose rows add, after every dimensionless column, its physical value in a column named with
  the unit (α → ``speed_mps``, ``speed_kmh``; τ → ``t_s``; w̃ → ``w_mm``; ηM → ``mass_kg``;
  q → ``f_Hz``; η̃Pc → ``contact_force_N``; :data:`PHYSICAL_COLUMNS`), all through one helper,
  :func:`physical_records`, with the scales of :class:`~trackstab_exact.scaling.PhysicalScaling`
  (a bare v_ref converts the velocities only).

Results that are arrays (``flexibility`` on arrays, ``sam_time_series``) are numpy arrays with
the same methods (:class:`ArrayResult`); ``stability`` returns an ``int`` with the details
(:class:`StabilityVerdict`); a precision-mode flexibility is an Arb ball that prints the digits
it certifies (:class:`CertifiedBall`).  The bare values stay what they were: arithmetic,
comparisons, indexing and ``isinstance`` checks behave as on the bare value.
"""

from __future__ import annotations

import csv
import io
import re
from fractions import Fraction
from pathlib import Path

import flint
import mpmath
import numpy as np

from trackstab_exact.core.numbers import to_fraction
from trackstab_exact.records import (LOG10_2, cell_text, csv_text, format_table, numeric_cell, numeric_records,
                                     records_to_frame)
from trackstab_exact.scaling import PhysicalScaling, velocity_conversions

__all__ = ["TableMixin", "format_table", "cell_text", "numeric_records", "PHYSICAL_COLUMNS", "physical_records",
           "conversions_of", "ArrayResult", "CertifiedBall"]

#: Results with more rows than this print their head and tail only (like pandas).
MAX_ROWS = 60
HEAD_ROWS = 5


# ------------------------------------------------------------------------------ the mixin
class TableMixin:
    """Adds ``__str__`` (table), ``to_frame()``, ``to_csv(path)`` and ``to_physical(scaling)``."""

    table_title: str | None = None

    def table_rows(self) -> list[dict]:  # pragma: no cover - implemented by subclasses
        """The rows as printed, with the values as exact as the result holds them."""
        raise NotImplementedError

    def to_records(self) -> list[dict]:
        """The rows with numbers (:func:`numeric_records`): floats, ints and bools, and a
        ``<name>_exact`` string column after a column whose values a float does not hold."""
        return numeric_records(self._records_at(range(self._n_records())))

    # long results override these two to print without building every record
    def _n_records(self) -> int:
        return len(self.table_rows())

    def _records_at(self, idx) -> list[dict]:
        recs = self.table_rows()
        return [recs[i] for i in idx]

    def _table_text(self, title) -> str:
        n = self._n_records()
        if n <= MAX_ROWS:
            return format_table(self._records_at(range(n)), title)
        idx = list(range(HEAD_ROWS)) + list(range(n - HEAD_ROWS, n))
        rows = self._records_at(idx)
        rows = rows[:HEAD_ROWS] + [None] + rows[HEAD_ROWS:]
        ncol = len(rows[0])
        return format_table(rows, title, footer=f"[{n} rows x {ncol} columns] (to_frame() or to_csv() for all)")

    def __str__(self) -> str:
        return self._table_text(self.table_title)

    def to_frame(self):
        """A pandas DataFrame of :meth:`to_records` with numeric (float64/int64/bool) columns and
        ``<name>_exact`` string columns for values with more digits than a float64 (needs pandas)."""
        return records_to_frame(self._records_at(range(self._n_records())))

    def to_csv(self, path=None) -> str:
        """Write the rows as CSV to ``path`` (if given) and return the CSV text: decimals with
        every digit a value holds (the rows of :meth:`table_rows`)."""
        rows = self._records_at(range(self._n_records()))
        buf = io.StringIO()
        if rows:
            w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
            w.writeheader()
            for r in rows:
                w.writerow({k: csv_text(v) for k, v in r.items()})
        text = buf.getvalue()
        if path is not None:
            Path(path).write_text(text)
        return text

    def to_physical(self, scaling, *, load=None) -> "PhysicalView":
        """The same rows with the physical value next to every dimensionless column.

        Parameters
        ----------
        scaling : PhysicalScaling or number
            The scaling of :meth:`~trackstab_exact.params.TrackParams.from_physical`, or the
            reference speed v_ref in m/s (Eq. 10), which converts the velocity ratios only.
        load : number or None
            The load P in N of a result with deflections or forces (w̃ → mm, η̃Pc → N): the
            force on the track, ηC times the result's unit force.  Default: the weight M g of the
            result's moving mass ηM (g = 9.81 m/s², :data:`~trackstab_exact.scaling.GRAVITY`); a
            result without a mass (a steady shape) needs it.

        Returns
        -------
        ~trackstab_exact.physical_view.PhysicalView
            The rows with, after each dimensionless column, its physical columns named with
            their unit (:data:`PHYSICAL_COLUMNS`): α → ``speed_mps``, ``speed_kmh``
            (``alpha_lo`` → ``speed_lo_mps`` …), τ → ``t_s``, q → ``f_Hz``, p → ``wavelength_m``,
            ξ → ``x_m``, ηM → ``mass_kg``, κc → ``k_c_N_per_m``, w̃ → ``w_mm`` (``z_mm``,
            ``u_s_mm`` …), η̃Pc → ``contact_force_N``, a growth rate → ``growth_rate_1_per_s``.
            It prints, converts (``to_frame``, ``to_csv``) like the result, whose attributes
            it passes through.

        Raises
        ------
        ValueError
            For a result with no column to convert (with a bare v_ref: with no α), and for
            deflections or forces with neither ``load`` nor a moving mass.

        Examples
        --------
        >>> import trackstab_exact as ts
        >>> sc = ts.TrackParams.from_physical(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="48e6",
        ...                                   k_b="108e6", k_f="60e6", c_p=2000, c_b=2000, c_f=2000)
        >>> row = ts.stability(sc.params, "0.5", 60).to_physical(sc).to_records()[0]
        >>> row["speed_kmh"], row["mass_kg"]
        (1454.77116336717, 2909.54232673434)
        """
        from trackstab_exact.physical_view import PhysicalView

        return PhysicalView.of(self, scaling, load=load)

    def _physical_exact(self, idx) -> list | None:
        """The exact values behind the rounded cells of the rows ``idx`` (one dict per row,
        column → value), for :meth:`to_physical`; None when the cells are the values."""
        return None


# ------------------------------------------------------------------------------ physical units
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
    from trackstab_exact.params import is_terminating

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


# ------------------------------------------------------------------------------ arrays
class ArrayResult(np.ndarray):
    """A numpy array that also prints as a table, converts to frames/CSV and plots.

    Subclasses set ``_meta`` (a dict of the inputs) and implement ``table_rows``.  Anything
    computed from it (``a + 1``, ``a[2:]``, ``a.max()``) is a plain ndarray or scalar; the
    array itself is :attr:`values`.
    """

    _meta: dict

    def __new__(cls, values, **meta):
        obj = np.asarray(values).view(cls)
        obj._meta = meta
        return obj

    def __array_finalize__(self, obj):
        # a view keeps the description only if it is the same array (not .real of a complex
        # array, not a reshaped one); otherwise it prints as a plain ndarray
        same = isinstance(obj, np.ndarray) and obj.shape == self.shape and obj.dtype == self.dtype
        self._meta = getattr(obj, "_meta", {}) if same else {}

    def __array_wrap__(self, arr, context=None, return_scalar=False):
        plain = np.asarray(arr).view(np.ndarray)
        return plain[()] if return_scalar else plain

    def __getitem__(self, key):
        r = super().__getitem__(key)
        return r.view(np.ndarray) if isinstance(r, np.ndarray) else r

    def __reduce__(self):
        base = self.values.copy()
        return (_rebuild_array_result, (type(self), base, dict(self._meta)))

    def __getattr__(self, name):
        meta = self.__dict__.get("_meta") or {}
        if name in meta:
            return meta[name]
        raise AttributeError(f"{type(self).__name__} has no attribute {name!r}")

    @property
    def values(self) -> np.ndarray:
        """The bare numpy array."""
        return self.view(np.ndarray)

    def __str__(self) -> str:
        if not self._meta:
            return str(self.values)
        return TableMixin.__str__(self)

    def __repr__(self) -> str:
        if not self._meta:
            return repr(self.values)
        return str(self)


def _rebuild_array_result(cls, values, meta):
    return cls(values, **meta)


# ------------------------------------------------------------------------------ balls
class CertifiedBall(flint.acb):
    """An Arb complex ball (python-flint ``acb``) that prints the digits it certifies.

    Everything else is the ``acb``: arithmetic, ``.real``, ``.mid()``, ``.rad()``, ``.overlaps``
    (results of arithmetic are plain ``acb``).  ``digits`` is the number of significant digits
    its radius guarantees (what ``print`` shows).
    """

    guarantee = "certified: an Arb ball that contains the true value, printed to the digits its radius certifies"

    def __init__(self, value, digits: int | None = None):
        super().__init__(value)  # an exact copy of the ball (midpoint and radius)
        bits = self.rel_accuracy_bits()
        have = max(1, int(bits * LOG10_2)) if bits > 0 else 1
        self.digits = have if digits is None else max(1, min(int(digits), have))

    def __str__(self) -> str:
        return self.str(self.digits, radius=True)

    def __repr__(self) -> str:
        return self.str(self.digits, radius=True)


def certified(ball, digits: int | None = None) -> CertifiedBall:
    """``ball`` as a :class:`CertifiedBall` printing ``min(digits, certified digits)`` digits."""
    return CertifiedBall(ball, digits)
