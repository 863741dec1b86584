"""A result seen in physical units (:meth:`trackstab_exact.results.TableMixin.to_physical`): its
rows with the physical columns after the dimensionless ones, converted by the one helper
:func:`trackstab_exact.results.physical_records` with the scales of
:class:`~trackstab_exact.scaling.PhysicalScaling`."""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

import mpmath
import numpy as np

from trackstab_exact.results import (LOADED_QUANTITIES, PHYSICAL_COLUMNS, TableMixin, cell_text, conversions_of,
                                     physical_records, v_ref_of)
from trackstab_exact.scaling import KMH_PER_MPS, PhysicalScaling

__all__ = ["PhysicalView", "RecordRows"]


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
    """Rows (dicts with the same keys) as a result: printed, converted and seen in physical units."""

    rows: tuple
    title: str = ""

    @property
    def table_title(self) -> str:  # type: ignore[override]
        return self.title or None

    def table_rows(self) -> list[dict]:
        return [dict(r) for r in self.rows]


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
