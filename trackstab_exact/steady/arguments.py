"""Argument checks particular to the steady-state stage (the shared ones are in
:mod:`trackstab_exact.core.checks`)."""

from __future__ import annotations

import numpy as np

from trackstab_exact.core.numbers import to_fraction

__all__ = ["LAYERS", "check_layer", "real_array"]

#: the numerator polynomial of each layer's deflection (over d3st)
LAYERS = {"beam": "d2st", "sleeper": "nVst", "ballast": "nUst"}


def check_layer(layer) -> str:
    if layer not in LAYERS:
        raise ValueError(f"layer must be one of {sorted(LAYERS)}, got {layer!r}")
    return layer


def real_array(x, name, *, nonnegative=False, positive=False) -> np.ndarray:
    """A float array from scalar/array input; ValueError naming ``name`` for NaN/inf/sign."""
    if isinstance(x, np.generic):
        x = x.item()
    if isinstance(x, (list, tuple, np.ndarray)):
        arr = np.asarray(x)
        if arr.dtype == object or arr.dtype.kind in "US":
            arr = np.array([float(to_fraction(v, name)) for v in arr.ravel()]).reshape(arr.shape)
        elif arr.dtype.kind == "c":
            if np.any(arr.imag != 0):
                raise ValueError(f"{name} must be real")
            arr = arr.real
        arr = arr.astype(float)
        if arr.size == 0:
            raise ValueError(f"{name} is empty")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} must be finite (got NaN or inf)")
    else:
        arr = np.asarray(float(to_fraction(x, name)))
    if positive and np.any(arr <= 0):
        raise ValueError(f"{name} must be > 0")
    if nonnegative and np.any(arr < 0):
        raise ValueError(f"{name} must be >= 0")
    return arr
