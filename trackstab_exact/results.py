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
* ``to_physical(scaling, load=None)`` — a :class:`PhysicalView`
  whose rows add, after every dimensionless column, its physical value in a column named with
  the unit (α → ``speed_mps``, ``speed_kmh``; τ → ``t_s``; w̃ → ``w_mm``; ηM → ``mass_kg``;
  q → ``f_Hz``; η̃Pc → ``contact_force_N``; :data:`PHYSICAL_COLUMNS`), all through one helper,
  :func:`physical_records`, with the scales of :class:`~trackstab_exact.scaling.PhysicalScaling`
  (a bare v_ref converts the velocities only).

Results that are arrays (``flexibility`` on arrays, ``sam_time_series``) are numpy arrays with
the same methods (:class:`ArrayResult`); ``stability`` returns an ``int`` with the details
(:class:`StabilityVerdict`); a precision-mode flexibility is an Arb ball that prints the digits
it certifies (:class:`CertifiedBall`).  The bare values stay what they were: arithmetic,
comparisons, indexing and ``isinstance`` checks behave as on the bare values.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import ClassVar

import flint
import mpmath
import numpy as np

from trackstab_exact.physical_columns import (LOADED_QUANTITIES, PHYSICAL_COLUMNS, conversions_of, physical_records,
                                              v_ref_of)
from trackstab_exact.records import (LOG10_2, cell_text, csv_text, format_table, numeric_records,
                                     records_to_frame)
from trackstab_exact.scaling import KMH_PER_MPS, PhysicalScaling

__all__ = ["TableMixin", "SequenceResult", "PhysicalView", "RecordRows", "draw", "format_table", "cell_text", "numeric_records",
           "PHYSICAL_COLUMNS", "physical_records", "conversions_of", "ArrayResult", "CertifiedBall"]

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
        PhysicalView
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
        return PhysicalView.of(self, scaling, load=load)

    def _physical_exact(self, idx) -> list | None:
        """The exact values behind the rounded cells of the rows ``idx`` (one dict per row,
        column → value), for :meth:`to_physical`; None when the cells are the values."""
        return None


# ------------------------------------------------------------------------------ sequences
class SequenceResult:
    """A result that is a sequence of its items: ``len``, iteration and indexing read the field
    named by ``items_field`` (a class attribute: ``"intervals"``, ``"branches"`` …)."""

    items_field: ClassVar[str]

    def __len__(self):
        return len(getattr(self, self.items_field))

    def __iter__(self):
        return iter(getattr(self, self.items_field))

    def __getitem__(self, i):
        return getattr(self, self.items_field)[i]


# ------------------------------------------------------------------------------ plots
def draw(name: str, *args, **kw):
    """Call the function ``name`` of :mod:`trackstab_exact.plotting` — what a result's ``.plot()``
    does.  The one call from a result up to the presentation layer, made when it is called
    (the layer table of the imports, tests/interfaces/test_layers.py, admits this edge only)."""
    from trackstab_exact import plotting

    return getattr(plotting, name)(*args, **kw)


# ------------------------------------------------------------------------------ physical views
def _as_mpf(x) -> mpmath.mpf:
    """An mpf of a Fraction (at 30 digits) or of an mpf."""
    if isinstance(x, Fraction):
        with mpmath.workdps(30):
            return mpmath.mpf(x.numerator) / x.denominator
    return mpmath.mpf(x)


def _scalar_attr(obj, name):
    """``obj.name`` when it is one real number (not an array, not a bool), else None."""
    try:
        v = getattr(obj, name, None)
    except Exception:  # pragma: no cover - a property that cannot be evaluated
        return None
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (Fraction, mpmath.mpf, float, int, np.floating)):
        return None
    return v


@dataclass(frozen=True)
class RecordRows(TableMixin):
    """Rows (dicts with the same keys) as a result: printed, converted, written and seen in
    physical units.  ``empty_columns`` is the CSV header of a table without rows."""

    rows: tuple
    title: str = ""
    empty_columns: tuple = ()

    @property
    def table_title(self) -> str:  # type: ignore[override]
        return self.title or None

    def table_rows(self) -> list[dict]:
        return [dict(r) for r in self.rows]

    def write_csv(self, path) -> None:
        """The rows as CSV (every digit a value holds); a header only when there are none."""
        if self.rows:
            self.to_csv(path)
        else:
            Path(path).write_text(",".join(self.empty_columns) + "\n")
        print(f"wrote {path}")


@dataclass(frozen=True)
class PhysicalView(TableMixin):
    """A result seen in physical units: its rows with the physical columns after the
    dimensionless ones (:meth:`TableMixin.to_physical`).

    Attribute access falls through to the result (``view.intervals``, ``view.alpha`` …);
    :meth:`mps` and :meth:`kmh` convert any α.

    Attributes
    ----------
    result : the result
    v_ref : mpmath.mpf
        The reference speed in m/s.
    scaling : PhysicalScaling or None
        None for a bare v_ref (velocities only).
    load : Fraction, mpmath.mpf or None
        The load P in N of the deflections and forces (None: none converted).
    conversions : dict
        The unit conversions applied (quantity → UnitConversion's).
    """

    result: object
    v_ref: object  # mpmath.mpf, m/s
    scaling: object = None
    load: object = None
    conversions: dict = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        if self.conversions is None:
            object.__setattr__(self, "conversions", conversions_of(self.scaling if self.scaling is not None
                                                                    else self.v_ref))

    @classmethod
    def of(cls, result, scaling, *, load=None) -> "PhysicalView":
        """The view of ``result`` for ``scaling`` (see :meth:`TableMixin.to_physical`)."""
        name = type(result).__name__
        sc = scaling if isinstance(scaling, PhysicalScaling) else None
        v_ref = v_ref_of(scaling)
        n = result._n_records()
        cols = list(result._records_at(range(1))[0]) if n else []
        quantities = {PHYSICAL_COLUMNS[c][1] for c in cols if c in PHYSICAL_COLUMNS}
        scalar_alpha = _scalar_attr(result, "alpha") is not None
        if sc is None:
            if n and "speed" not in quantities and not scalar_alpha:
                raise ValueError(f"{name} holds no velocity ratio α to convert with a bare v_ref (a "
                                 "PhysicalScaling from TrackParams.from_physical converts its other columns)")
            return cls(result, v_ref, None, None)
        if load is None and quantities & set(LOADED_QUANTITIES):
            eta_M = _scalar_attr(result, "eta_M")
            if eta_M is None:
                loaded = [c for c in cols if PHYSICAL_COLUMNS.get(c, (None, None))[1] in LOADED_QUANTITIES]
                raise ValueError(f"{name} has deflections or forces ({', '.join(loaded)}): give load=, the "
                                 "force P in N on the track (for a moving mass its weight M g, "
                                 "PhysicalScaling.weight_of)")
            load = sc.weight_of_eta_M(eta_M)
        eta_C = _scalar_attr(result, "eta_C") or 1
        conversions = sc.unit_conversions(load, eta_C)
        if n and not quantities & set(conversions) and not scalar_alpha:
            raise ValueError(f"{name} has no column with a physical unit (columns: {', '.join(cols)})")
        return cls(result, v_ref, sc, None if load is None else sc.force_n(1, load), conversions)  # P in N, checked

    @property
    def table_title(self) -> str:  # type: ignore[override]
        base = getattr(self.result, "table_title", None) or type(self.result).__name__
        a = self._scalar_alpha()
        at = "" if a is None else (f"; α = {cell_text(a)}: v = {mpmath.nstr(self.velocity, 10)} m/s = "
                                   f"{mpmath.nstr(self.velocity_kmh, 10)} km/h")
        more = ""
        if self.scaling is not None:
            e = _scalar_attr(self.result, "eta_M")
            if e is not None and "mass" in self.conversions:
                more += f"; ηM = {cell_text(e)}: M = {mpmath.nstr(self.scaling.mass_of_eta_M(e), 8)} kg"
            if "time" in self.conversions and self._has("time"):
                more += f"; t = τ·{mpmath.nstr(_as_mpf(self.conversions['time'][0].factor), 8)} s"
            if self.load is not None and self._has("deflection", "force"):
                w_st = self.conversions["deflection"][0].factor
                more += (f"; P = {mpmath.nstr(_as_mpf(self.load), 8)} N: w_st = "
                         f"{mpmath.nstr(_as_mpf(w_st), 6)} mm")
        return f"{base} (v = α·v_ref, v_ref = {mpmath.nstr(self.v_ref, 8)} m/s{at}{more})"

    def _has(self, *quantities) -> bool:
        n = self.result._n_records()
        cols = self.result._records_at(range(1))[0] if n else {}
        return any(PHYSICAL_COLUMNS.get(c, (None, None))[1] in quantities for c in cols)

    def _scalar_alpha(self):
        return _scalar_attr(self.result, "alpha")

    def __getattr__(self, name):
        if name.startswith("__"):
            raise AttributeError(name)
        return getattr(self.result, name)

    def mps(self, alpha) -> mpmath.mpf:
        """v = α v_ref in m/s."""
        from trackstab_exact.core.numbers import to_fraction

        a = to_fraction(alpha, "alpha")
        with mpmath.workdps(30):
            return mpmath.mpf(a.numerator) / a.denominator * self.v_ref

    def kmh(self, alpha) -> mpmath.mpf:
        """v = 3.6 α v_ref in km/h."""
        with mpmath.workdps(30):
            return self.mps(alpha) * KMH_PER_MPS

    @property
    def velocity(self) -> mpmath.mpf:
        """v [m/s] of a result holding one α (``result.alpha``)."""
        a = self._scalar_alpha()
        if a is None:
            raise AttributeError(f"{type(self.result).__name__} holds no single α; use mps(alpha)")
        return self.mps(a)

    @property
    def velocity_kmh(self) -> mpmath.mpf:
        with mpmath.workdps(30):
            return self.velocity * KMH_PER_MPS

    def _exact_rows(self, idx):
        idx = list(idx)
        rows = self.result._physical_exact(idx) if hasattr(self.result, "_physical_exact") else None
        if rows is not None:
            return rows
        if self.result._n_records() != 1:
            return None
        return {c: v for c in PHYSICAL_COLUMNS if (v := _scalar_attr(self.result, c)) is not None}

    def table_rows(self) -> list[dict]:
        return self._records_at(range(self.result._n_records()))

    def _n_records(self) -> int:
        return self.result._n_records()

    def _records_at(self, idx) -> list[dict]:
        idx = list(idx)
        return physical_records(self.result._records_at(idx), self.conversions, self._exact_rows(idx))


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
