"""Critical, false critical and pseudocritical velocities from the steady-state sweep (Table 3).

:func:`pseudocritical_velocities` locates the local extremes of the three curves of a
:func:`~trackstab_exact.steady.sweep.parametric_sweep` (coarse sweep, then refinement to
``refine`` in α), attaches them to the exact critical velocities
(:func:`trackstab_exact.resonance.critical_velocities`) and to the exact pseudocritical
candidates (:func:`~trackstab_exact.steady.candidates.pseudocritical_candidates`), and reports
for each region the CV/FCV/PCV, the α of each extreme and whether they coincide (the paper's
"ambiguous").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, NamedTuple

import numpy as np

from trackstab_exact.guards import check_params
from trackstab_exact.core.numbers import real_arg, real_range
from trackstab_exact.params import TrackParams
from trackstab_exact.results import SequenceResult, TableMixin
from trackstab_exact.steady.arguments import check_layer
from trackstab_exact.steady.candidates import WINDOW_FACTOR, pseudocritical_candidates
from trackstab_exact.steady.sweep import SteadySweep, parametric_sweep

__all__ = ["PseudocriticalVelocity", "PseudocriticalAnalysis", "SweepExtreme", "pseudocritical_velocities"]


class SweepExtreme(NamedTuple):
    """A local extreme of a sweep curve: which curve, its refined α, the value there, its grid α.

    A named tuple, so the older positional reading ``(curve, alpha, value, grid_alpha)`` holds.
    """

    curve: str
    alpha: float
    value: float
    grid_alpha: float


@dataclass(frozen=True)
class PseudocriticalVelocity:
    """One critical (CV), false critical (FCV) or pseudocritical (PCV) velocity (Table 3).

    Attributes
    ----------
    label : str
        ``"CV1"``…``"CV3"``, ``"FCV"``, ``"PCV1"``, ``"PCV2"``…
    kind : str
        ``"CV"``, ``"FCV"`` or ``"PCV"``.
    alpha : float
        The velocity ratio: the exact resonance for CV/FCV; for a PCV the α of the largest
        ``|extreme|`` of w̃ over the beam.
    alpha_max, alpha_min, alpha_active : float or None
        α of the local maximum of max_ξ w̃, of the local minimum of min_ξ w̃ and of the
        local maximum of ``|w̃(0)|`` in the region (largest of each if several) (undamped CV/FCV: the resonance itself,
        where the deflection diverges).  ``None`` if that curve has no extreme there.
    grid_alphas : tuple
        The same three α as found on the coarse grid (step ``step``, the paper's α-step).
    extremes : tuple of SweepExtreme
        All local extremes found in the region: (curve, α refined, value, α on the grid).
    ambiguous : bool
        The paper's "ambiguous": on the coarse grid (the paper's α-step) the three extremes do
        not fall at the same α.
    spread : float
        max − min of the three refined α.
    damping : tuple
        (ηp, ηb, ηf) used in the sweep.
    candidate : complex or None
        For a PCV, the exact candidate α (:func:`pseudocritical_candidates`) of the region.
    """

    label: str
    kind: str
    alpha: float
    alpha_max: float | None
    alpha_min: float | None
    alpha_active: float | None
    grid_alphas: tuple
    extremes: tuple
    ambiguous: bool
    spread: float
    damping: tuple
    candidate: complex | None = None

    @property
    def guarantee(self) -> str:
        """Certified resonance (CV, FCV) or a grid convergence check (PCV)."""
        if self.kind in ("CV", "FCV"):
            return ("certified: alpha is the resonance of critical_velocities (as a float); the extremes "
                    "alpha_max, alpha_min, alpha_active are a grid convergence check")
        return ("convergence check: extremes located on α-grids of step, refine and refine/10 "
                "(ambiguous, spread)")


@dataclass(frozen=True, eq=False)
class PseudocriticalAnalysis(SequenceResult, TableMixin):
    """The CVs, FCVs and PCVs of one parameter set (a sequence of :class:`PseudocriticalVelocity`).

    Attributes
    ----------
    params : TrackParams
        As analysed (its damping is the sweep's).
    items : tuple of PseudocriticalVelocity, sorted by α
    sweep : SteadySweep
        The coarse sweep.
    other_extremes : tuple of SweepExtreme
        Local extremes of the sweep outside every CV/FCV/PCV region.
    step, refine : float
    """

    params: TrackParams
    items: tuple
    sweep: SteadySweep = field(repr=False)
    other_extremes: tuple = ()
    step: float = 1e-3
    refine: float = 1e-4

    guarantee: ClassVar[str] = ("convergence check: extremes located on α-grids of step, refine and "
                                "refine/10; the CV and FCV resonances inside are certified")

    items_field = "items"

    @property
    def table_title(self) -> str:  # type: ignore[override]
        return (f"Critical and pseudocritical velocities (steady-state sweep, damping "
                f"{tuple(float(d) for d in self.params.damping)}) for {self.params}")

    def by_label(self, label: str) -> PseudocriticalVelocity:
        for it in self.items:
            if it.label == label:
                return it
        raise KeyError(label)

    def table_rows(self) -> list[dict]:
        def f(x):
            return "" if x is None else round(x, 6)

        rows = []
        for it in self.items:
            rows.append({"label": it.label, "kind": it.kind, "alpha": round(it.alpha, 6),
                         "alpha_max": f(it.alpha_max), "alpha_min": f(it.alpha_min),
                         "alpha_active": f(it.alpha_active),
                         "grid": "/".join("-" if x is None else f"{x:.6g}" for x in it.grid_alphas),
                         "ambiguous": it.ambiguous,
                         "spread": round(it.spread, 6),
                         "candidate": "" if it.candidate is None else
                         f"{it.candidate.real:.5f}{it.candidate.imag:+.5f}i",
                         "damping": "/".join(f"{float(d):g}" for d in it.damping)})
        return rows


@dataclass(frozen=True)
class _Region:
    """The α-window [lo, hi] that owns the extremes of one CV/FCV (exact resonance) or PCV
    (exact candidate ``cand``) around ``center``."""

    kind: str
    label: str
    center: float
    half: float
    cand: complex | None
    lo: float = -math.inf
    hi: float = math.inf

    def __contains__(self, a: float) -> bool:
        return self.lo <= a <= self.hi


def _analysed_params(params: TrackParams, damping) -> TrackParams:
    if damping is None:
        return params.undamped_copy()
    if isinstance(damping, str) and damping == "params":
        return params
    return params.with_damping(real_arg(damping, "damping", nonnegative=True))


def _regions(res, cands, step: float, P: TrackParams) -> list:
    """Regions of the resonances and candidates, each cut halfway to its neighbours.

    CV/FCV: ±max(2 %, 5 steps); PCV: Re α ± 3|Im α|, at least ±5 steps; both at least
    ±min(25 %, 1.5 η) of α with damping η (damping moves the extremes away from the undamped
    resonances / candidates).  PCVs are numbered by the missing critical velocities.
    """
    shift = min(0.25, 1.5 * float(max(P.damping)))
    regions = []
    for r in res:
        a = float(r.alpha)
        regions.append(_Region(r.kind, f"CV{r.branch}" if r.kind == "CV" else "FCV", a,
                               max(0.02 * a, 5 * step, shift * a), None))
    present = {r.branch for r in res if r.kind == "CV"}
    missing = [k for k in (1, 2, 3) if k not in present]
    for j, c in enumerate(cands):
        lab = f"PCV{missing[j]}" if len(cands) == len(missing) else f"PCV{j + 1}"
        regions.append(_Region("PCV", lab, c.alpha_re,
                               max(WINDOW_FACTOR * abs(c.alpha_im), 5 * step, shift * c.alpha_re),
                               complex(c.alpha)))
    regions.sort(key=lambda g: g.center)
    out = []
    for i, g in enumerate(regions):
        a_lo, a_hi = g.center - g.half, g.center + g.half
        if i > 0:
            a_lo = max(a_lo, 0.5 * (regions[i - 1].center + g.center))
        if i + 1 < len(regions):
            a_hi = min(a_hi, 0.5 * (regions[i + 1].center + g.center))
        out.append(_Region(g.kind, g.label, g.center, g.half, g.cand, a_lo, a_hi))
    return out


def _alpha_grid(alpha_range, step, res, cands, P) -> np.ndarray:
    """The coarse α-grid (default (step, 1.15 × the largest resonance or candidate)), off the
    undamped resonances themselves."""
    if alpha_range is None:
        top = max([float(r.alpha) for r in res] + [c.alpha_re for c in cands] + [0.1])
        lo, hi = step, 1.15 * top
    else:
        lo, hi = (float(v) for v in real_range(alpha_range, "alpha_range", positive=True))
    n = int(math.floor((hi - lo) / step)) + 1
    if n > 200_000:
        raise ValueError(f"alpha_range/step gives {n} points; increase step")
    grid = np.round(lo + step * np.arange(n), 12)
    if P.undamped:
        for r in res:
            grid = grid[np.abs(grid - float(r.alpha)) > 1e-9]
    return grid


def _local_extremes(y, kind):
    """Indices of interior local maxima (kind=+1) or minima (−1) of y."""
    s = kind * y
    return np.nonzero((s[1:-1] > s[:-2]) & (s[1:-1] >= s[2:]))[0] + 1


def _refine_alpha(P, layer, a0, da, curve, kind, levels=2):
    """Refine a local extreme of a sweep curve around a0 on grids of step da, da/10, …"""
    a = a0
    for lev in range(levels):
        h = da / (10 ** lev)
        grid = np.round(a + h * np.arange(-10, 11), 12)
        grid = grid[grid > 0]
        y = parametric_sweep(P, grid, layer=layer, progress=False).curve(curve)
        j = int(np.argmax(np.abs(y))) if kind == 0 else int(np.argmax(kind * y))
        a = float(grid[j])
        val = float(y[j])
    return a, val


def _sweep_extremes(S: SteadySweep, P, layer, refine, regions) -> list:
    """The refined local extremes of max_ξ w̃, min_ξ w̃ and |w̃(0)| (without numerical zeros and,
    undamped, the grid points next to a resonance, where the curves diverge)."""
    found = []
    for curve, kind in (("max", 1), ("min", -1), ("active", 0)):
        y = S.curve(curve)
        ys = np.abs(y) if kind == 0 else y
        floor = 1e-8 * float(np.abs(y).max())
        for i in _local_extremes(ys, 1 if kind == 0 else kind):
            if abs(y[i]) <= floor:
                continue  # numerical zeros (e.g. w̃(0) ≈ 0 between resonances, undamped)
            ai = float(S.alphas[i])
            if P.undamped and any(g.kind != "PCV" and ai in g for g in regions):
                continue  # undamped, the curves diverge at the resonance itself
            a, v = _refine_alpha(P, layer, ai, refine, curve, kind)
            found.append(SweepExtreme(curve, a, v, ai))
    return found


def _pick(extremes, curve, kind):
    """(α refined, α on the grid) of the most extreme entry of ``curve`` (a name or names)."""
    names = (curve,) if isinstance(curve, str) else curve
    sel = [e for e in extremes if e.curve in names]
    if not sel:
        return None, None
    e = max(sel, key=lambda e: abs(e.value)) if kind == 0 else max(sel, key=lambda e: kind * e.value)
    return float(e.alpha), float(e.grid_alpha)


def _velocity(g: _Region, inside: list, P: TrackParams, step: float) -> PseudocriticalVelocity:
    """The CV/FCV/PCV of region ``g`` from the extremes ``inside`` it."""
    if g.kind in ("CV", "FCV") and P.undamped:
        am = an = aa = g.center
        grid3 = (am, an, aa)
    else:
        am, gm = _pick(inside, "max", 1)
        an, gn = _pick(inside, "min", -1)
        aa, ga = _pick(inside, "active", 0)
        grid3 = (gm, gn, ga)
    alphas = [x for x in (am, an, aa) if x is not None]
    spread = (max(alphas) - min(alphas)) if alphas else 0.0
    gl = [x for x in grid3 if x is not None]
    ambiguous = bool(gl) and (max(gl) - min(gl)) > 0.5 * step
    alpha = g.center
    if g.kind == "PCV":
        best = _pick(inside, ("max", "min"), 0)[0]
        alpha = best if best is not None else g.center
    return PseudocriticalVelocity(
        label=g.label, kind=g.kind, alpha=float(alpha), alpha_max=am, alpha_min=an,
        alpha_active=aa, grid_alphas=grid3, extremes=tuple(sorted(inside, key=lambda e: e.alpha)),
        ambiguous=ambiguous, spread=float(spread), damping=P.damping, candidate=g.cand)


def pseudocritical_velocities(params: TrackParams, *, damping=None, alpha_range=None,
                              step=1e-3, refine=1e-4, layer: str = "beam",
                              progress=None) -> PseudocriticalAnalysis:
    """Critical, false critical and pseudocritical velocities from the steady-state sweep.

    A coarse :func:`parametric_sweep` over ``alpha_range`` (step ``step``) finds the local
    extremes of max_ξ w̃, min_ξ w̃ and ``|w̃(0)|``; each is refined on grids of step ``refine`` and
    ``refine``/10.  Regions: the exact resonances (:func:`~trackstab_exact.resonance.critical_velocities`,
    CV/FCV) and the exact candidates (:func:`pseudocritical_candidates`, PCV), each owning the
    extremes inside its window (CV/FCV: ±max(2 %, 5 steps); PCV: Re α ± 3|Im α|, at least
    ±5 steps; both at least ±min(25 %, 1.5 η) of α with damping η, since damping moves the
    extremes; windows are cut halfway to the neighbouring region).  PCVs are numbered by the
    critical velocities that are missing (CV1, CV2, CV3: the branches of the dispersion
    curves), so Case 2 (only CV3) has PCV1 and PCV2.

    Parameters
    ----------
    params : TrackParams
    damping : None, "params" or number
        ``None`` (default): undamped, radiation limit (ηp = ηb = ηf = 0, as Fig. 5 states; this
        reproduces Table 3).  ``"params"``: the damping of ``params``.  A number η: equal
        damping ηp = ηb = ηf = η.
    alpha_range : (lo, hi), optional
        Default (step, 1.15 × the largest resonance or candidate).
    step, refine : float
        Coarse step and first refinement step (the second is refine/10).

    Returns
    -------
    PseudocriticalAnalysis

    Examples
    --------
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case2")                 # μs = 6, μb = 35, κp = 30, κb = 7, undamped
    >>> A = pseudocritical_velocities(P, alpha_range=(0.12, 0.18))
    >>> p = A.by_label("PCV1")
    >>> round(p.alpha, 3), p.ambiguous                    # Table 3: PCV1 = 0.149, ambiguous
    (0.149, True)
    """
    from trackstab_exact.resonance import critical_velocities

    params = check_params(params)
    check_layer(layer)
    step = float(real_arg(step, "step", positive=True))
    refine = float(real_arg(refine, "refine", positive=True))
    P = _analysed_params(params, damping)
    res = critical_velocities(params.undamped_copy(), digits=15)
    cands = pseudocritical_candidates(params)
    grid = _alpha_grid(alpha_range, step, res, cands, P)
    S = parametric_sweep(P, grid, layer=layer, progress=progress)
    regions = _regions(res, cands, step, P)
    found = _sweep_extremes(S, P, layer, refine, regions)
    items, used = [], set()
    for g in regions:
        inside = [e for e in found if e.alpha in g]
        used.update(inside)
        items.append(_velocity(g, inside, P, step))
    others = tuple(sorted((e for e in found if e not in used), key=lambda e: e.alpha))
    return PseudocriticalAnalysis(P, tuple(items), S, others, step, refine)
