"""The verdict of :func:`~trackstab_exact.instability.stability`: the count N of unstable
mass-induced frequencies as an ``int`` that prints as a table and locates its roots."""

from __future__ import annotations

from trackstab_exact.results import TableMixin, cell_text, draw


class StabilityVerdict(int):
    """Result of :func:`trackstab_exact.stability`: the count N of unstable mass-induced
    frequencies (Im q_M < 0), **as an int** (``N == 0``, ``int(N)``, ``N > 0`` work as on an int),
    with the inputs and the verdict.

    Attributes
    ----------
    N : int
    stable : bool
    verdict : str  ("stable" or "unstable")
    params, alpha, eta_M, method : the inputs
    crossings : tuple of InstabilityPoint
        method="branches": the instability points at α with 0 < ηM_k < ηM (where roots crossed
        the real q-axis on the way up from ηM = 0); () for the argument principle.
    roots : tuple of complex
        Unstable roots q_M located by :meth:`locate_roots` (Green's route, float); () until then.
    """

    def __new__(cls, N, *, params=None, alpha=None, eta_M=None, method="argument", crossings=(), roots=(),
                kappa_c=None, vehicle=None):
        obj = super().__new__(cls, int(N))
        d = obj.__dict__
        d.update(params=params, alpha=alpha, eta_M=eta_M, method=method, crossings=tuple(crossings),
                 roots=tuple(roots), kappa_c=kappa_c, vehicle=vehicle)
        return obj

    def __setattr__(self, name, value):
        raise AttributeError("StabilityVerdict is immutable")

    def __getnewargs_ex__(self):
        d = self.__dict__
        return (int(self),), {k: d[k] for k in ("params", "alpha", "eta_M", "method", "crossings", "roots",
                                                "kappa_c", "vehicle")}

    def __getstate__(self):
        return None

    @property
    def N(self) -> int:
        return int(self)

    @property
    def stable(self) -> bool:
        return int(self) == 0

    @property
    def verdict(self) -> str:
        return "stable" if self.stable else "unstable"

    @property
    def guarantee(self) -> str:
        """What the count rests on, a-posteriori by either method (docs/precision.md)."""
        how = ("the crossings 0 < ηM_k < ηM of the error-bounded instability_points scan" if self.method == "branches"
               else "the argument principle on error-bounded samples of π − 2ηM q²K (not an enclosure)")
        return f"a-posteriori: N from {how}"

    table_title = "stability of the moving mass (N = number of q_M with Im q_M < 0)"

    def table_rows(self) -> list[dict]:
        row = {"alpha": self.alpha, "eta_M": self.eta_M, "N": int(self), "verdict": self.verdict,
               "method": self.method}
        if self.kappa_c is not None:
            row["kappa_c"] = self.kappa_c
        if self.vehicle is not None:
            row = {"vehicle": self.vehicle.describe(), **row}
        if self.crossings:
            row["crossings_q"] = " ".join(f"{float(p.q):.6g}" for p in self.crossings)
        if self.roots:
            row["unstable_roots"] = " ".join(f"{r.real:.6g}{r.imag:+.3g}j" for r in self.roots)
        return [row]

    # the TableMixin methods, without making the int a dataclass
    to_records = TableMixin.to_records
    _n_records = TableMixin._n_records
    _records_at = TableMixin._records_at
    _table_text = TableMixin._table_text
    to_frame = TableMixin.to_frame
    to_csv = TableMixin.to_csv
    to_physical = TableMixin.to_physical

    def __str__(self) -> str:
        return self._table_text(self.table_title)

    def __repr__(self) -> str:
        a = "?" if self.alpha is None else cell_text(self.alpha)
        e = "?" if self.eta_M is None else cell_text(self.eta_M)
        return f"StabilityVerdict(N={int(self)}, {self.verdict}, alpha={a}, eta_M={e}, method={self.method!r})"

    def __format__(self, spec: str) -> str:
        return format(int(self), spec)  # f"{N}" is the number

    def locate_roots(self) -> "StabilityVerdict":
        """A copy with the unstable roots q_M (Im q_M < 0) located by the Green's route.

        Secant iterations (:func:`trackstab_exact.characteristic_root`) from the closest approach
        of the D-decomposition curve to (1, 0) and from every crossing of the real axis; the
        distinct roots with Im q_M < 0 are kept.  Float accuracy; ``len(roots)`` may be below N
        when a root is not reached from these starts (the count N stays the certified answer).

        Examples
        --------
        >>> from trackstab_exact import TrackParams, stability
        >>> P = TrackParams.preset("case4").with_damping("1e-2")
        >>> N = stability(P, "0.5", 100).locate_roots()
        >>> int(N), [complex(round(q.real, 4), round(q.imag, 4)) for q in N.roots]
        (2, [(0.0451-0.0069j)])
        """
        if self.stable:
            return self
        from trackstab_exact.green import characteristic_root, d_decomposition
        from .points import instability_points

        kc = self.kappa_c
        who = self.eta_M if self.vehicle is None else self.vehicle  # a vehicle names its own contact
        kc_arg = kc if self.vehicle is None else None
        seeds = [d_decomposition(self.params, self.alpha, who, kappa_c=kc_arg).closest_q]
        crossings = self.crossings or tuple(p for p in instability_points(self.params, self.alpha, kappa_c=kc_arg,
                                                                          vehicle=self.vehicle)
                                            if 0 < float(p.eta_M) < float(self.eta_M))
        seeds += [complex(float(p.q), -1e-3 * float(p.q)) for p in crossings]
        found = []
        for s in seeds:
            try:
                r = characteristic_root(self.params, self.alpha, who, s, kappa_c=kc_arg)
            except ValueError:
                continue
            if r.imag < 0 and r.real > 0 and all(abs(r - f) > 1e-8 * max(1.0, abs(r)) for f in found):
                found.append(r)
        found.sort(key=lambda z: z.real)
        return StabilityVerdict(int(self), params=self.params, alpha=self.alpha, eta_M=self.eta_M,
                                method=self.method, crossings=self.crossings, roots=found, kappa_c=kc,
                                vehicle=self.vehicle)

    def plot(self, ax=None, **kw):
        """The curve f(q) = π − 2ηM q² K(0, q) for real q ≥ 0 and its mirror (its winding about 0
        is the count; see :func:`trackstab_exact.plotting.plot_stability`)."""
        return draw("plot_stability", self, ax=ax, **kw)
