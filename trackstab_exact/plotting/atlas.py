"""Plots of a critical-velocity atlas (an xarray Dataset from :func:`trackstab_exact.atlas`).

A heat map over two axes with the moving-force CV as contour lines and the paper's four
Table 3 cases marked where they fall, or line plots over one axis.  A contact-spring axis is
labelled κc; a fixed contact spring is named in the title.
"""

from __future__ import annotations

import numpy as np

from trackstab_exact import api as ts

__all__ = ["plot_atlas", "select_slice"]

_CASES = ("case1", "case2", "case3", "case4")
_STATUS_STYLE = {  # code: (label, marker, colour) for the points that are not "ok"
    2: ("no instability in α-range", "o", "0.55"),
    3: ("unstable from the α-range start", "v", "tab:purple"),
    4: ("past static buckling", "s", "k"),
    5: ("incomplete (value not proven)", "D", "tab:orange"),
    6: ("failed", "x", "tab:red"),
}


def select_slice(ds, var: str, keep: tuple, sel: dict | None = None):
    """``ds[var]`` reduced to the dimensions ``keep``: other dimensions are selected by ``sel``
    (nearest value) or dropped when they have length 1.  Also returns the status of the slice."""
    if var not in ds.data_vars:
        raise ValueError(f"{var!r} is not in the atlas; it has {', '.join(sorted(ds.data_vars))}")
    sel = dict(sel or {})
    bad = [d for d in sel if d not in ds.dims]
    if bad:
        raise ValueError(f"cannot select {bad[0]!r}: the atlas' dimensions are {', '.join(ds.dims)}")
    for d in keep:
        if d not in ds.dims:
            raise ValueError(f"{d!r} is not an axis of the atlas; its axes are {', '.join(ds.dims)}")
    da = ds[var]
    status_name = f"{var}_status" if f"{var}_status" in ds else "status"
    st = ds[status_name]
    for name in list(da.dims):
        if name in keep:
            continue
        if name in sel:
            da = da.sel({name: sel[name]}, method="nearest")
            if name in st.dims:
                st = st.sel({name: sel[name]}, method="nearest")
        elif da.sizes[name] == 1:
            da = da.isel({name: 0})
            if name in st.dims:
                st = st.isel({name: 0})
        else:
            raise ValueError(f"the atlas has {da.sizes[name]} values of {name}: choose one with "
                             f"sel={{'{name}': value}} (CLI: --sel {name}=VALUE)")
    for name in list(st.dims):
        if name not in keep:
            st = st.isel({name: 0}) if name not in sel else st.sel({name: sel[name]}, method="nearest")
    return da.transpose(*keep), st.transpose(*keep)


def _edges(v: np.ndarray, log: bool) -> np.ndarray:
    """Cell edges around the grid values: midpoints (geometric on a log axis)."""
    if len(v) == 1:
        return np.array([v[0] / 1.5, v[0] * 1.5]) if log else np.array([v[0] - 0.5, v[0] + 0.5])
    w = np.log(v) if log else v
    mid = (w[1:] + w[:-1]) / 2
    e = np.concatenate([[w[0] - (mid[0] - w[0])], mid, [w[-1] + (w[-1] - mid[-1])]])
    return np.exp(e) if log else e


def _log(ds, dim) -> bool:
    return ds[dim].attrs.get("spacing") == "log"


_SHORT = {"mass_cv": "mass CV α", "force_cv": "lowest force CV α", "n_intervals": "unstable α-intervals",
          "mass_cv_q": "q at the mass CV", "force_cv_p": "p at the force CV", "kappa_c": "contact spring κc"}


def _label(ds, name) -> str:
    a = ds[name].attrs if name in ds.variables else {}
    text = _SHORT.get(name, a.get("long_name", name))
    if len(text) > 60:
        text = name
    units = a.get("units", "")
    return f"{text} [{units}]" if units and units != "1" else text


def plt_setp(cs, effects) -> None:
    """Path effects on a contour set (its lines are one collection in matplotlib >= 3.8)."""
    cs.set_path_effects(effects)


def _case_points(ds, x, y):
    """(label, x, y) of the Table 3 cases whose (x, y) lie in the plotted window; cases at the
    same place share one label ("Cases 3, 4")."""
    out = []
    for name in _CASES:
        P = ts.TrackParams.preset(name)
        try:
            xv = float(getattr(P, x))
            yv = float(getattr(P, y)) if y is not None else None
        except AttributeError:  # an axis the presets do not set (damping)
            return []
        inside = float(ds[x].min()) <= xv <= float(ds[x].max())
        if y is not None:
            inside = inside and float(ds[y].min()) <= yv <= float(ds[y].max())
        if inside:
            out.append((name[-1], xv, yv))
    merged = {}
    for k, xv, yv in out:
        merged.setdefault((xv, yv), []).append(k)
    return [(("Case " if len(ks) == 1 else "Cases ") + ", ".join(ks), xv, yv) for (xv, yv), ks in merged.items()]


def _mark_status(ax, st, x, y):
    for code, (label, marker, colour) in _STATUS_STYLE.items():
        mask = np.asarray(st.values) == code
        if not mask.any():
            continue
        if y is None:
            xs = np.asarray(st[x].values)[mask]
            ax.plot(xs, np.zeros_like(xs), ls="", marker=marker, color=colour, label=label,
                    transform=ax.get_xaxis_transform(), clip_on=False)
        else:
            X, Y = np.meshgrid(st[x].values, st[y].values, indexing="ij")
            ax.plot(X[mask], Y[mask], ls="", marker=marker, color=colour, mfc="none", ms=5, label=label)


def plot_atlas(ds, x: str, y: str | None = None, var: str = "mass_cv", *, sel: dict | None = None,
               ax=None, contours: bool = True, mark_cases: bool = True, title: str | None = None):
    """Heat map of ``var`` over the axes ``x``, ``y`` (or lines over ``x`` when ``y`` is None).

    Parameters
    ----------
    ds : xarray.Dataset
        An atlas (:func:`trackstab_exact.atlas`, or ``xarray.open_zarr`` of its store).
    x, y : str
        Axis names; ``y=None`` draws ``var`` against ``x`` (one line per ηM when ``var`` has
        the ``eta_M`` dimension and ``sel`` does not fix it) with the force CV dashed.
    var : str
        A data variable (``mass_cv``, ``force_cv``, ``n_intervals``, ``mass_cv_kmh`` …).
    sel : dict, optional
        Values (nearest) of the other dimensions, e.g. ``{"eta_M": 60}``.
    contours : bool
        Heat map: the lowest moving-force CV as labelled contour lines (if computed).
    mark_cases : bool
        Mark the paper's Table 3 cases whose values of ``x`` (and ``y``) lie in the window.

    Returns
    -------
    matplotlib.figure.Figure
        Points whose answer is not "ok" are blank in the map and marked by their status.
    """
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 5.5) if y else (7.5, 4.5), layout="constrained")
    else:
        fig = ax.figure
    if y is None:
        _lines(ds, ax, x, var, sel, mark_cases)
    else:
        if x == y:
            raise ValueError("x and y must be different axes")
        _heat(ds, fig, ax, x, y, var, sel, contours, mark_cases)
    ax.set_title(title if title is not None else _title(ds, var, sel))
    return fig


def _title(ds, var, sel) -> str:
    bits = [var]
    if sel:
        bits.append(", ".join(f"{k} = {v:g}" if isinstance(v, (int, float)) else f"{k} = {v}" for k, v in sel.items()))
    damping = ds.attrs.get("damping")
    if damping not in (None, "", "base") and "damping" not in ds.dims:
        bits.append(f"ηp = ηb = ηf = {damping}")
    kappa_c = ds.attrs.get("kappa_c")
    if kappa_c not in (None, "") and "kappa_c" not in ds.dims:
        bits.append(f"contact spring κc = {kappa_c}")
    return "atlas: " + "; ".join(bits)


def _heat(ds, fig, ax, x, y, var, sel, contours, mark_cases):
    da, st = select_slice(ds, var, (x, y), sel)
    Z = np.asarray(da.values, dtype=float)
    X, Y = np.asarray(ds[x].values, float), np.asarray(ds[y].values, float)
    m = ax.pcolormesh(_edges(X, _log(ds, x)), _edges(Y, _log(ds, y)), Z.T, shading="flat", cmap="viridis")
    fig.colorbar(m, ax=ax, label=_label(ds, var))
    if _log(ds, x):
        ax.set_xscale("log")
    if _log(ds, y):
        ax.set_yscale("log")
    if contours and "force_cv" in ds and len(X) > 1 and len(Y) > 1:
        f, _ = select_slice(ds, "force_cv", (x, y), {k: v for k, v in (sel or {}).items() if k != "eta_M"})
        F = np.asarray(f.values, float)
        if np.isfinite(F).sum() >= 4 and np.nanmax(F) > np.nanmin(F):
            from matplotlib import patheffects

            halo = [patheffects.withStroke(linewidth=2.2, foreground="k")]
            cs = ax.contour(X, Y, F.T, levels=8, colors="w", linewidths=0.9)
            plt_setp(cs, halo)
            for t in ax.clabel(cs, fmt="%.3g", fontsize=7):
                t.set_path_effects(halo)
            ax.plot([], [], color="w", lw=0.9, path_effects=halo, label="force CV α (contours)")
    _mark_status(ax, st, x, y)
    if mark_cases:
        for label, xv, yv in _case_points(ds, x, y):
            ax.plot(xv, yv, marker="*", ms=12, color="tab:orange", mec="k")
            ax.annotate(label, (xv, yv), textcoords="offset points", xytext=(6, 4), fontsize=8)
    ax.set_xlabel(_label(ds, x))
    ax.set_ylabel(_label(ds, y))
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="best", framealpha=0.6)


def _lines(ds, ax, x, var, sel, mark_cases):
    keep = (x, "eta_M") if "eta_M" in ds[var].dims and "eta_M" not in (sel or {}) and ds.sizes["eta_M"] > 1 \
        else (x,)
    da, st = select_slice(ds, var, keep, sel)
    X = np.asarray(ds[x].values, float)
    if len(keep) == 2:
        for k, e in enumerate(ds["eta_M"].values):
            ax.plot(X, np.asarray(da.isel(eta_M=k).values, float), marker=".", label=f"{var}, ηM = {e:g}")
    else:
        ax.plot(X, np.asarray(da.values, float), marker=".", label=var)
    if var != "force_cv" and "force_cv" in ds and ds[var].attrs.get("units") == "1" and var.endswith("cv"):
        f, _ = select_slice(ds, "force_cv", (x,), {k: v for k, v in (sel or {}).items() if k != "eta_M"})
        ax.plot(X, np.asarray(f.values, float), "k--", lw=1, label="force CV (lowest)")
    st1 = st if st.ndim == 1 else st.isel({d: 0 for d in st.dims if d != x})
    _mark_status(ax, st1, x, None)
    if mark_cases:
        for label, xv, _ in _case_points(ds, x, None):
            ax.axvline(xv, color="tab:orange", lw=0.8, ls=":")
            ax.annotate(label, (xv, 1), xycoords=("data", "axes fraction"), xytext=(2, -12),
                        textcoords="offset points", fontsize=8, color="tab:orange")
    if _log(ds, x):
        ax.set_xscale("log")
    ax.set_xlabel(_label(ds, x))
    ax.set_ylabel(_label(ds, var))
    ax.legend(fontsize=7, loc="best")
