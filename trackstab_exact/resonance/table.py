"""Results of the resonance stage: :class:`Resonance`, :class:`ResonanceTable`, the structure check
every route passes, and the comparison of two tables (:func:`resonance_agreement`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mpmath

from trackstab_exact.errors import ResonanceCountError
from trackstab_exact.params import TrackParams
from trackstab_exact.results import SequenceResult, TableMixin, conversions_of, physical_records

__all__ = ["Resonance", "ResonanceTable", "check_resonance_structure", "resonance_agreement"]


@dataclass(frozen=True)
class Resonance:
    """One resonant pair of the undamped moving force.

    Attributes
    ----------
    alpha : mpmath.mpf
        Critical velocity ratio α = v/v_ref (Eq. 10).
    p : mpmath.mpf
        Wavenumber of the double root of d3st (Sec. 3.3).
    kind : str
        ``"CV"`` (local minimum of α_k(p): a critical velocity) or ``"FCV"`` (local maximum:
        a false critical velocity), Sec. 3.4.
    branch : int
        Dispersion branch ϖ_k (1, 2, 3 from the lowest) the tangency lies on; the paper's
        CV1/CV2/CV3 subscript.
    alpha_err, p_err : mpmath.mpf or None
        Certified bounds on ``|true − value|`` (exact route); ``None`` for the modal route.
    """

    alpha: mpmath.mpf
    p: mpmath.mpf
    kind: str
    branch: int
    alpha_err: mpmath.mpf | None = None
    p_err: mpmath.mpf | None = None

    @property
    def guarantee(self) -> str:
        """Certified (exact route, with error bounds) or a convergence check (modal route)."""
        if self.alpha_err is None:
            return "convergence check: modal route (grid scan refined in mpmath), no error bound"
        return ("certified: alpha and p within alpha_err and p_err of the true values (Arb enclosures "
                "of the roots of an exact resultant)")

    @property
    def label(self) -> str:
        """The paper's label: ``CV1``, ``CV2``, ``CV3`` (subscript = branch) or ``FCV``."""
        return f"CV{self.branch}" if self.kind == "CV" else "FCV"

    @property
    def frequency(self) -> mpmath.mpf:
        """ϖ = α p, the natural frequency the force excites (Eq. 69)."""
        return self.alpha * self.p


@dataclass(frozen=True)
class ResonanceTable(SequenceResult, TableMixin):
    """The sorted resonant pairs (α, p) of the undamped moving force (Sec. 3.3, Table 3).

    Iterable, indexable; ``print(table)`` gives an aligned table, ``to_records()``,
    ``to_frame()`` (pandas) and ``to_csv(path)`` the rows.

    Attributes
    ----------
    params : TrackParams
    resonances : tuple of Resonance
        Sorted by α (ascending).
    digits : int
        Significant digits of every α and p.
    method : str
        ``"exact"`` (resultant, certified) or ``"modal"`` (Sec. 3.4 scan, uncertified).
    prec : int
        Final working precision in bits.
    scaling : PhysicalScaling or None
        If set (see :meth:`with_scaling`), the records are those of :meth:`to_physical` (speeds in
        m/s and km/h, wavelengths in m).
    """

    params: TrackParams
    resonances: tuple
    digits: int
    method: str
    prec: int
    scaling: object = field(default=None, compare=False)

    @property
    def guarantee(self) -> str:
        """What ``method`` implies (the precision contract, docs/precision.md)."""
        if self.method == "exact":
            return ("certified: every α and p correctly rounded to digits (Arb enclosures of the roots "
                    "of an exact resultant)")
        return ("convergence check: log grid scan of the dispersion branches refined in mpmath at "
                "digits + 15; not certified (the cross-check)")

    items_field = "resonances"

    @property
    def table_title(self) -> str:  # type: ignore[override]
        return (f"Critical velocities of a moving force ({self.method} route, {self.digits} digits; "
                f"damping ignored) for {self.params}")

    @property
    def alphas(self) -> tuple:
        return tuple(r.alpha for r in self.resonances)

    @property
    def kinds(self) -> tuple:
        return tuple(r.kind for r in self.resonances)

    @property
    def branches(self) -> tuple:
        return tuple(r.branch for r in self.resonances)

    def with_scaling(self, scaling) -> "ResonanceTable":
        """A copy whose records are those of :meth:`to_physical` (``scaling``: a PhysicalScaling;
        None: the dimensionless table)."""
        return ResonanceTable(self.params, self.resonances, self.digits, self.method, self.prec, scaling)

    def to_physical(self, scaling, *, load=None):
        """The table with the speed of every α (``speed_mps``, ``speed_kmh``) and the wavelength
        2π/(pχ) of every p (``wavelength_m``), from the exact α and p
        (:meth:`trackstab_exact.results.TableMixin.to_physical`).

        Examples
        --------
        >>> import trackstab_exact as ts
        >>> sc = ts.TrackParams.from_physical(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="48e6",
        ...                                   k_b="108e6", k_f="60e6")
        >>> row = ts.critical_velocities(sc.params, digits=12).to_physical(sc).to_records()[0]
        >>> row["speed_kmh"], row["wavelength_m"]
        (2860.80756162, 3.4886168238)
        """
        return TableMixin.to_physical(self.with_scaling(None), scaling, load=load)

    def _physical_exact(self, idx) -> list:
        return [{"alpha": self.resonances[i].alpha, "p": self.resonances[i].p} for i in idx]

    def table_rows(self) -> list[dict]:
        rows = []
        for i, r in enumerate(self.resonances, 1):
            rows.append({"#": i, "label": r.label, "kind": r.kind, "branch": r.branch,
                         "alpha": mpmath.nstr(r.alpha, self.digits, min_fixed=-6, max_fixed=12, strip_zeros=False),
                         "p": mpmath.nstr(r.p, self.digits, min_fixed=-6, max_fixed=12, strip_zeros=False)})
        if self.scaling is not None:
            rows = physical_records(rows, conversions_of(self.scaling), self._physical_exact(range(len(rows))))
        return rows


def check_resonance_structure(res, params: TrackParams, method: str) -> None:
    """Raise :class:`ResonanceCountError` unless ``res`` (Resonances sorted by α) has the
    structure the theory proves (package docstring, "How the count 1, 3, 5 arises"): a count of
    1, 3 or 5, kinds alternating CV, FCV, CV, … in α, and on every branch the pattern
    min, max, min, … in increasing p with an odd count on branch 3 and an even one on 1, 2."""
    details = {"params": str(params), "method": method,
               "pairs": [{"alpha": mpmath.nstr(r.alpha, 20), "p": mpmath.nstr(r.p, 20),
                          "kind": r.kind, "branch": r.branch} for r in res]}
    n = len(res)
    if n not in (1, 3, 5):
        raise ResonanceCountError(
            f"found {n} resonant pairs (expected 1, 3 or 5) for {params}; details: {details['pairs']}",
            details)
    kinds = [r.kind for r in res]
    expect = ["CV" if i % 2 == 0 else "FCV" for i in range(n)]
    if kinds != expect:
        raise ResonanceCountError(
            f"the kinds {kinds} do not alternate CV, FCV, CV, … in α for {params}; "
            f"details: {details['pairs']}", details)
    for k in (1, 2, 3):
        on = sorted((r for r in res if r.branch == k), key=lambda r: r.p)
        ks = [r.kind for r in on]
        if ks != ["CV" if i % 2 == 0 else "FCV" for i in range(len(ks))] or \
                (len(ks) % 2 == 1) != (k == 3):
            raise ResonanceCountError(
                f"branch {k} carries stationary points {ks} in increasing p, which contradicts its "
                f"end behaviour (module docstring) for {params}; details: {details['pairs']}", details)


def resonance_agreement(a: ResonanceTable, b: ResonanceTable) -> dict:
    """Compare two resonance tables (e.g. the exact and the modal route).

    Returns a dict: ``count_agree``, ``labels_agree`` (same count, kinds and branches in the
    same order) and ``digits``: the smallest number of agreeing significant digits over all α
    and p, −log10 of the largest relative difference (``math.inf`` if identical; ``0`` if the
    counts differ).

    Examples
    --------
    The modal route at 15 digits against the exact route (30 digits) for Case 4:

    >>> from trackstab_exact import TrackParams, critical_velocities, modal_critical_velocities
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> ok = resonance_agreement(critical_velocities(P), modal_critical_velocities(P, 15, n_grid=300))
    >>> ok["count_agree"], ok["labels_agree"], ok["digits"] > 14
    (True, True, True)
    """
    count = len(a) == len(b)
    labels = count and all(x.kind == y.kind and x.branch == y.branch for x, y in zip(a, b))
    if not count:
        return {"count_agree": False, "labels_agree": False, "digits": 0}
    worst = mpmath.mpf(0)
    with mpmath.workdps(max(a.digits, b.digits) + 10):
        for x, y in zip(a, b):
            for u, v in ((x.alpha, y.alpha), (x.p, y.p)):
                worst = max(worst, abs(u - v) / abs(u))
        d = math.inf if worst == 0 else float(-mpmath.log10(worst))
    return {"count_agree": True, "labels_agree": bool(labels), "digits": d}
