"""Reproductions of the paper's figures (the last stage: results → plots → files).

Each module ``fig_<name>.py`` here defines ``make(outdir, fast) -> list[Path]`` (PNG, PDF and the
plotted data as CSV) and ``PROVIDES``: the figure numbers (or names) it draws.  A module that draws
several figures accepts ``only=`` (a set of ``"fig_NN"`` names) to draw a subset and has
``DESCRIPTIONS`` (figure → one line); :func:`describe_figure` falls back to the first paragraph
of the module's docstring.
Long computations go through :func:`trackstab_exact.cached_call`, so a second run is fast.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from pathlib import Path

__all__ = ["available_figures", "describe_figure", "reproduce_figure", "reproduce_all"]


def _modules():
    pkg = Path(__file__).resolve().parent
    for info in sorted(pkgutil.iter_modules([str(pkg)]), key=lambda m: m.name):
        if info.name.startswith("fig_"):
            yield importlib.import_module(f"{__name__}.{info.name}")


def available_figures() -> dict:
    """Map figure number (int) or name (str) → the module that draws it.

    Examples
    --------
    The paper's figure numbers this package reproduces, each with its module:

    >>> figs = available_figures()
    >>> 5 in figs and 20 in figs, figs[20].__name__
    (True, 'trackstab_exact.figures.fig_20')
    """
    out = {}
    for mod in _modules():
        for key in getattr(mod, "PROVIDES", ()):
            out[key] = mod
    return out


def describe_figure(fig) -> str:
    """One line saying what figure ``fig`` (a number or name of :func:`available_figures`) shows.

    >>> describe_figure(19).startswith("Fig. 19:")
    True
    """
    figs = available_figures()
    key = _key(fig)
    if key not in figs:
        raise ValueError(f"no reproduction of figure {fig!r}")
    mod = figs[key]
    own = getattr(mod, "DESCRIPTIONS", {}).get(key)
    if own:
        return own
    para = (mod.__doc__ or "").strip().split("\n\n")[0]
    return " ".join(para.split())


def _key(fig):
    s = str(fig).strip().lower().removeprefix("fig").removeprefix("_").removeprefix(".")
    return int(s) if s.isdigit() else s


def reproduce_figure(fig, outdir=".", *, fast: bool = False) -> list[Path]:
    """Draw one of the paper's figures into ``outdir``; returns the files written.

    ``fig`` is the figure number (``19``, ``"19"``, ``"fig19"``) or a name from
    :func:`available_figures` (``"dispersion"``, ``"finite_beam"``).
    """
    figs = available_figures()
    key = _key(fig)
    if key not in figs:
        raise ValueError(f"no reproduction of figure {fig!r}; available: "
                         f"{', '.join(str(k) for k in sorted(figs, key=lambda k: (isinstance(k, str), k)))}")
    mod = figs[key]
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    if "only" in inspect.signature(mod.make).parameters and isinstance(key, int):
        return mod.make(outdir, fast, only={f"fig_{key:02d}"})
    return mod.make(outdir, fast)


def reproduce_all(outdir=".", *, fast: bool = False, progress=None) -> list[Path]:
    """Every reproduced figure into ``outdir`` (each module once)."""
    from tqdm import tqdm

    from trackstab_exact.progress import resolve

    mods = list(_modules())
    written = []
    for mod in tqdm(mods, desc="figures", unit="module", disable=not resolve(progress)):
        written += mod.make(Path(outdir), fast)
    return written
