"""Global maximum and minimum of a steady deflection written as a sum of exponentials.

The sum is scanned on a grid fine enough for its shortest wave, continued outwards until the
envelope of every decaying term is negligible, and refined by Newton steps on w̃'(ξ) = 0.
Undamped, waves radiated along the real poles do not decay; the supremum over the beam then
includes their amplitude sum (approached far from the load: reported at ξ = ±∞).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trackstab_exact.steady.terms import PoleTerms, SideTerms

__all__ = ["SideExtremes", "BeamExtremes", "side_extremes", "beam_extremes"]


@dataclass(frozen=True)
class SideExtremes:
    """Max and min of f(η) over η ≥ 0, where (η = inf: approached far away), and the bound
    ``truncated`` on what a longer scan could add (0 if complete)."""

    vmax: float
    emax: float
    vmin: float
    emin: float
    truncated: float


@dataclass(frozen=True)
class BeamExtremes:
    """Max and min of w̃ over the whole beam, their ξ (±inf: radiated waves) and the scan's tail."""

    w_max: float
    xi_max: float
    w_min: float
    xi_min: float
    tail: float


def _refine_extreme(f: SideTerms, eta0, lo, hi, sign):
    """Newton on f'(η) = 0 from η0 inside [lo, hi]; sign = +1 for max, −1 for min."""
    x = eta0
    for _ in range(30):
        f1 = f([x], 1)[0]
        f2 = f([x], 2)[0]
        if sign * f2 >= 0 or f2 == 0:
            break
        step = -f1 / f2
        xn = min(max(x + step, lo), hi)
        if abs(xn - x) <= 1e-14 * max(1.0, abs(x)):
            x = xn
            break
        x = xn
    return x


def _scan_length(mag, gam, dec, relevant, tol, total) -> float:
    """Where the decaying envelope Σ|c| e^{−γη} falls below tol·Σ|c| (inf if nothing decays)."""
    if not np.any(dec & relevant):
        return 0.0
    g = gam[dec & relevant]
    m = mag[dec & relevant]
    gmin = max(float(g.min()), 1e-300)
    env_end = float(np.log(max(m.sum(), 1e-300) / (tol * total)) / gmin) if gmin > 0 else math.inf
    return max(env_end, 0.0)


def _scan(f: SideTerms, n: int, h: float):
    """((max, η), (min, η)) of f on the grid η = 0, h, …, (n−1)h (in chunks)."""
    best_max, best_min = (-math.inf, 0.0), (math.inf, 0.0)
    chunk = 20_000
    for s in range(0, n, chunk):
        eta = np.arange(s, min(n, s + chunk)) * h
        v = f(eta)
        i1, i0 = int(np.argmax(v)), int(np.argmin(v))
        if v[i1] > best_max[0]:
            best_max = (float(v[i1]), float(eta[i1]))
        if v[i0] < best_min[0]:
            best_min = (float(v[i0]), float(eta[i0]))
    return best_max, best_min


def side_extremes(f: SideTerms, *, points_per_wave=24, tol=1e-12, max_points=400_000) -> SideExtremes:
    """Global max and min of f(η) = Re Σ c e^{ikη} over η ≥ 0 (η = 0 included)."""
    k, c, per = f.k, f.c, f.persistent
    if k.size == 0:
        return SideExtremes(0.0, math.inf, 0.0, math.inf, 0.0)
    mag = np.abs(c)
    total = mag.sum()
    relevant = mag > 1e-9 * total
    kr = np.abs(k.real[relevant])
    kmax = max(float(kr.max()) if kr.size else 0.0, 1e-3)
    gam = np.where(per, 0.0, np.maximum(k.imag, 0.0))
    dec = ~per
    h = 2 * math.pi / kmax / points_per_wave
    # decay length: the scan ends where the decaying envelope is negligible
    env_end = _scan_length(mag, gam, dec, relevant, tol, total)
    pers_amp = float(mag[per].sum())
    X = max(min(env_end, h * max_points), 20 * h)
    n = int(math.ceil(X / h)) + 1
    best = _scan(f, n, h)
    Xend = (n - 1) * h
    trunc = float((mag[dec] * np.exp(-gam[dec] * Xend)).sum()) if np.any(dec) else 0.0
    out = []
    for (val, e0), sign in zip(best, (1, -1)):
        e = _refine_extreme(f, e0, max(e0 - h, 0.0), e0 + h, sign)
        v = float(f([e])[0])
        if sign * v < sign * val:
            e, v = e0, val
        if pers_amp > 0 and pers_amp > sign * v:
            # the radiated waves' amplitude sum is approached far from the load
            e, v = math.inf, sign * pers_amp
        out.append((v, e))
    if trunc <= tol * total:
        trunc = 0.0
    return SideExtremes(out[0][0], out[0][1], out[1][0], out[1][1], trunc)


def beam_extremes(T: PoleTerms, i: int, **kw) -> BeamExtremes:
    """Max and min of w̃ over the whole beam at row i (both sides of the load)."""
    up = side_extremes(T.side(i, True), **kw)
    dn = side_extremes(T.side(i, False), **kw)
    if up.vmax >= dn.vmax:
        vmax, xmax = up.vmax, up.emax
    else:
        vmax, xmax = dn.vmax, -dn.emax
    if up.vmin <= dn.vmin:
        vmin, xmin = up.vmin, up.emin
    else:
        vmin, xmin = dn.vmin, -dn.emin
    return BeamExtremes(vmax, xmax, vmin, xmin, max(up.truncated, dn.truncated))
