"""Regular / irregular classification of the instability lines (Sec. 5.3, properties (i)–(iv))."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from trackstab_exact.results import TableMixin

from .lines import InstabilityLines
from .settings import ASYMPTOTIC_TOP


@dataclass(frozen=True)
class Classification(TableMixin):
    """Result of :func:`classify`: "regular" when properties (i)–(iv) of Sec. 5.3 hold.

    ``failed`` lists the properties that fail ("i" … "iv"), ``details`` says where.
    """

    kind: str
    failed: tuple
    details: tuple
    boundaries: tuple

    guarantee: ClassVar[str] = ("none: a structural check of traced lines against the resonances (the "
                                "lines keep their own a-posteriori status)")

    table_title = "classification (Sec. 5.3)"

    @property
    def regular(self) -> bool:
        return self.kind == "regular"

    def table_rows(self):
        rows = [{"property": p, "holds": p not in self.failed,
                 "detail": "; ".join(d for d in self.details if d.startswith(f"({p})"))}
                for p in ("i", "ii", "iii", "iv")]
        return rows


def classify(lines, resonances, *, pcv=()) -> Classification:
    """Regular or irregular instability lines (Sec. 5.3).

    Parameters
    ----------
    lines : InstabilityLines or a sequence of them
        One damping level, or several (property (iii) compares levels).
    resonances : ResonanceTable or sequence of (alpha, kind) / objects with ``alpha``, ``kind``
        The moving-force resonances (:func:`trackstab_exact.critical_velocities`); CVs delimit
        the regions, FCVs are ignored (they have no effect on the lines, Sec. 5.3).
    pcv : sequence of numbers
        Pseudocritical velocities (Table 3) that delimit regions as well.

    Notes
    -----
    Properties (Sec. 5.3): (i) at most one branch in each region between consecutive CV/PCV
    (the last region extends to α → ∞); (ii) no branch crosses a CV or PCV; (iii) branches of
    lower damping lie below those of higher damping and do not cross; (iv) in every region
    but the last both ends of a branch go to infinite ηM (q → 0, or out through the top of the
    window), in the last region the left end goes to infinite ηM and the right end to ηM → 0
    (it leaves the window at its α-end with ηM decreasing).

    Examples
    --------
    Case 4 at damping 0.01 in 0.4 ≤ α ≤ 0.6: properties (i)–(iii) of Sec. 5.3 hold; (iv) does
    not, as the detail says (the branch of the last region, above CV3 ≈ 0.456, ends at the
    window's top ηM = 20):

    >>> from trackstab_exact import TrackParams, critical_velocities, instability_lines
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> c = classify(instability_lines(P, ("0.4", "0.6"), 20, digits=10), critical_velocities(P))
    >>> [row["holds"] for row in c.table_rows()], c.regular
    ([True, True, True, False], False)
    >>> c.table_rows()[3]["detail"]
    "(iv) η=0.01: branch 0 in the last region ends ('alpha_max', 'eta_M_max')"
    """
    levels = [lines] if isinstance(lines, InstabilityLines) else list(lines)
    if not levels or not all(isinstance(L, InstabilityLines) for L in levels):
        raise ValueError("lines must be an InstabilityLines or a non-empty sequence of them")
    bounds = _region_bounds(resonances, pcv)
    found = []  # (property, detail)
    for L in levels:
        found += _check_level(L, bounds)
    found += _check_ordering(levels, bounds)
    failed = {f for f, _d in found}
    kind = "regular" if not failed else "irregular"
    return Classification(kind, tuple(sorted(failed, key=["i", "ii", "iii", "iv"].index)),
                          tuple(d for _f, d in found), tuple(bounds))


def _region_bounds(resonances, pcv):
    """The sorted α of the CVs and PCVs that delimit the regions (FCVs ignored)."""
    bounds = []
    for r in resonances:
        if hasattr(r, "kind"):
            a, kind = r.alpha, r.kind
        else:
            a, kind = r
        if str(kind).upper().startswith("CV") or str(kind).upper() == "PCV":
            bounds.append(float(a))
    bounds = sorted(set(bounds + [float(x) for x in pcv]))
    if not bounds:
        raise ValueError("no CV or PCV given: the regions are undefined")
    return bounds


def _region(bounds, a):
    """0: left of the first bound, len(bounds): the last region."""
    return int(np.searchsorted(bounds, a))


def _check_level(L, bounds):
    """Properties (i), (ii), (iv) for the branches of one damping level: (property, detail)."""
    eta = float(max(L.params.damping))
    found, per = [], {}
    for i, b in enumerate(L.branches):
        ra, rb = _region(bounds, b.alpha_min), _region(bounds, b.alpha_max)
        if ra != rb:
            crossed = [c for c in bounds if b.alpha_min < c < b.alpha_max]
            found.append(("ii", f"(ii) η={eta:g}: branch {i} crosses α = "
                          + ", ".join(f"{c:.4g}" for c in crossed)))
        r = _region(bounds, 0.5 * (b.alpha_min + b.alpha_max))
        per.setdefault(r, []).append(i)
        bad_end = _check_ends(b, r == len(bounds))
        if bad_end:
            found.append(("iv", f"(iv) η={eta:g}: branch {i} " + bad_end))
    for r, idx in per.items():
        if len(idx) > 1:
            found.append(("i", f"(i) η={eta:g}: {len(idx)} branches in region {r}"))
    return found


def _check_ends(b, last_region):
    """Property (iv) for one branch: '' when it holds, else what is wrong."""
    e0, e1 = b.ends
    if b.closed:
        return "is closed"
    if last_region:
        dec = len(b.eta_M) > 1 and b.eta_M[-1] < b.eta_M[-2]
        right = e1 if b.alpha[-1] >= b.alpha[0] else e0
        left = e0 if b.alpha[-1] >= b.alpha[0] else e1
        if left not in ASYMPTOTIC_TOP or right != "alpha_max" or not dec:
            return f"in the last region ends {b.ends}"
    elif e0 not in ASYMPTOTIC_TOP or e1 not in ASYMPTOTIC_TOP:
        return f"ends {b.ends}"
    return ""


def _check_ordering(levels, bounds):
    """Property (iii): a branch of lower damping never rises above one of higher damping in the
    same region (sampled on 48 interior points of their common α-range)."""
    found = []
    levels_sorted = sorted(levels, key=lambda L: float(max(L.params.damping)), reverse=True)
    for hiL, loL in zip(levels_sorted, levels_sorted[1:]):
        for i, b in enumerate(loL.branches):
            for bh in hiL.branches:
                lo_a, hi_a = max(b.alpha_min, bh.alpha_min), min(b.alpha_max, bh.alpha_max)
                if hi_a <= lo_a or (_region(bounds, 0.5 * (lo_a + hi_a))
                                    != _region(bounds, 0.5 * (b.alpha_min + b.alpha_max))):
                    continue
                grid = np.linspace(lo_a, hi_a, 50)[1:-1]
                lo_e, hi_e = _branch_eta_at(b, grid), _branch_eta_at(bh, grid)
                ok = np.isfinite(lo_e) & np.isfinite(hi_e)
                if ok.any() and np.any(lo_e[ok] > hi_e[ok] * (1 + 1e-9)):
                    found.append(("iii", f"(iii) η={float(max(loL.params.damping)):g} branch {i} rises "
                                  f"above η={float(max(hiL.params.damping)):g} in α ∈ [{lo_a:.4g}, {hi_a:.4g}]"))
                    break
    return found


def _branch_eta_at(b, grid):
    """Lowest ηM of a branch at each α of ``grid`` (NaN where the branch does not reach)."""
    out = np.full(grid.shape, np.nan)
    A, E = b.alpha, b.eta_M
    for i in range(len(A) - 1):
        a0, a1 = A[i], A[i + 1]
        if a0 == a1:
            continue
        lo, hi = min(a0, a1), max(a0, a1)
        m = (grid >= lo) & (grid <= hi)
        if m.any():
            fr = (grid[m] - a0) / (a1 - a0)
            e = np.exp(np.log(E[i]) + fr * (np.log(E[i + 1]) - np.log(E[i])))
            out[m] = np.where(np.isnan(out[m]), e, np.minimum(out[m], e))
    return out
