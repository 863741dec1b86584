"""Parametric analysis of the steady state over α (Secs. 5.2–5.3, Figs. 5, 9–12).

For each α: the global maximum and minimum of w̃ over the whole beam and w̃(0) at the active
point, from the exponential-sum representation (:mod:`~trackstab_exact.steady.terms`,
:mod:`~trackstab_exact.steady.extremes`).  Every reported value at a finite ξ is recomputed
with :func:`~trackstab_exact.equivalent_flexibility.residue_integral` and checked against the
representation.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from trackstab_exact.params import TrackParams
from trackstab_exact.progress import resolve as resolve_progress
from trackstab_exact.results import TableMixin
from trackstab_exact.guards import check_params
from trackstab_exact.steady.arguments import check_layer, real_array
from trackstab_exact.steady.deflection import steady_deflection
from trackstab_exact.steady.extremes import beam_extremes
from trackstab_exact.steady.terms import steady_terms

__all__ = ["SteadySweep", "parametric_sweep"]


@dataclass(frozen=True, eq=False)
class SteadySweep(TableMixin):
    """Parametric analysis of the steady state (Figs. 5, 9–12).

    Attributes
    ----------
    params : TrackParams
        The model as analysed (its damping is the damping used).
    alphas : ndarray
    w_max, xi_max : ndarray
        Global maximum of w̃ over the beam and where (±inf: the supremum of undamped radiated
        waves, approached far from the load).
    w_min, xi_min : ndarray
        Global minimum and where.
    w_active : ndarray
        w̃(0), the deflection at the active point (AP).
    tail : ndarray
        Bound on what a longer ξ-scan could still change (0 when the scan is complete).
    layer : str
    """

    params: TrackParams
    alphas: np.ndarray = field(repr=False)
    w_max: np.ndarray = field(repr=False)
    xi_max: np.ndarray = field(repr=False)
    w_min: np.ndarray = field(repr=False)
    xi_min: np.ndarray = field(repr=False)
    w_active: np.ndarray = field(repr=False)
    tail: np.ndarray = field(repr=False)
    layer: str = "beam"

    guarantee: ClassVar[str] = ("a-posteriori: extremes over a ξ-grid of the exponential-sum form, tail "
                                "bounds what lies beyond it (verify=True re-checks them to 1e-7)")

    table_title = "Steady-state parametric analysis"

    @property
    def damping(self) -> tuple:
        return self.params.damping

    def table_rows(self) -> list[dict]:
        return [{"alpha": float(a), "w_max": float(b), "xi_max": float(c), "w_min": float(d),
                 "xi_min": float(e), "w_active": float(f)}
                for a, b, c, d, e, f in zip(self.alphas, self.w_max, self.xi_max, self.w_min,
                                            self.xi_min, self.w_active)]

    def curve(self, name: str) -> np.ndarray:
        """``"max"``, ``"min"`` or ``"active"``."""
        return {"max": self.w_max, "min": self.w_min, "active": self.w_active}[name]


def parametric_sweep(params: TrackParams, alphas, *, layer: str = "beam", progress=None,
                     verify: bool = True, max_points: int = 400_000, chunk: int = 64) -> SteadySweep:
    """Global max/min of the steady deflection over the beam and at the active point, per α.

    Parameters
    ----------
    params : TrackParams
        Damped, or undamped (radiation limit; the radiated waves then do not decay and the
        supremum over the beam includes their amplitude sum).
    alphas : array_like
        Velocity ratios α > 0.
    layer : {"beam", "sleeper", "ballast"}
    progress : bool or None
        tqdm progress bar (None: the session default, see :mod:`trackstab_exact.progress`).
    verify : bool
        Recompute w̃(0) and each extreme at finite ξ with ``residue_integral`` (through
        :func:`steady_deflection`) and check the exponential-sum representation against it.
    max_points : int
        Cap on the ξ-grid per side (lightly damped waves decay slowly); the result's ``tail``
        bounds what was left out.

    Returns
    -------
    SteadySweep

    Examples
    --------
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case2")                 # μs = 6, μb = 35, κp = 30, κb = 7, undamped
    >>> S = parametric_sweep(P, [0.3, 0.5], progress=False)
    >>> bool(np.all(S.w_min <= S.w_active) and np.all(S.w_active <= S.w_max))
    True
    """
    params = check_params(params)
    check_layer(layer)
    al = real_array(alphas, "alphas", positive=True).reshape(-1)
    n = al.size
    out = np.zeros((6, n))
    from tqdm.auto import tqdm

    bar = tqdm(total=n, desc="steady sweep", unit="α", disable=not resolve_progress(progress))
    try:
        for s in range(0, n, chunk):
            a = al[s:s + chunk]
            T = steady_terms(params, a, layer)
            for j in range(a.size):
                e = beam_extremes(T, j, max_points=max_points)
                out[:5, s + j] = (e.w_max, e.xi_max, e.w_min, e.xi_min, e.tail)
            out[5, s:s + a.size] = T.at_load()
            bar.update(a.size)
    finally:
        bar.close()
    vmax, xmax, vmin, xmin, tail, act = out
    if verify:
        _verify(params, al, layer, act, vmax, xmax, vmin, xmin)
        act = steady_deflection(params, al, 0.0, layer=layer)
    return SteadySweep(params, al, vmax, xmax, vmin, xmin, np.atleast_1d(act), tail, layer)


def _verify(params, al, layer, act, vmax, xmax, vmin, xmin):
    """RuntimeError unless residue_integral confirms w̃(0) and every extreme at finite ξ to 1e-7."""
    ref = np.atleast_1d(steady_deflection(params, al, 0.0, layer=layer))
    scale = np.maximum(np.maximum(np.abs(vmax), np.abs(vmin)), 1e-300)
    bad = np.abs(ref - act) > 1e-7 * scale
    for vals, xs in ((vmax, xmax), (vmin, xmin)):
        fin = np.isfinite(xs)
        if np.any(fin):
            r = np.atleast_1d(steady_deflection(params, al[fin], xs[fin], layer=layer))
            bad[fin] |= np.abs(r - vals[fin]) > 1e-7 * scale[fin]
    if np.any(bad):
        i = int(np.argmax(bad))
        raise RuntimeError(
            f"parametric_sweep: the pole-residue representation disagrees with residue_integral "
            f"at alpha = {al[i]!r} for {params} (ill-conditioned roots?)")
