"""The caches a process keeps, in one list: what each holds and how it is cleared.

Every in-memory cache of the package is made here (:func:`memoized`, a ``functools.lru_cache``
that is also registered) or registered here (:func:`register`, for a module's own dict or
counter), so that :func:`process_caches` lists them all and :func:`clear_caches`
(``ts.clear_caches()``) empties them: after it a call computes everything again, with the same
results.  The on-disk caches are not in this list: the compiled kernels
(:mod:`~trackstab_exact.core.jit`, ``$TRACKSTAB_NUMBA_CACHE``) and the result pickles of
:mod:`~trackstab_exact.cache` (``$TRACKSTAB_CACHE``) are files that a user deletes.

A cache of **compiled code** (``kind="compiled"``: the binding of a kernel) is listed too; it
holds no value of the model, so :func:`clear_caches` leaves it unless asked
(``compiled=True``).

>>> import trackstab_exact as ts
>>> names = [c.name for c in process_caches()]
>>> "instability.slices: complete slice scans" in names and "guards: static stability" in names
True
>>> cleared = ts.clear_caches()
>>> all(c.kind == "values" for c in process_caches() if c.name in cleared)
True
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Callable

__all__ = ["ProcessCache", "register", "memoized", "process_caches", "clear_caches"]


@dataclass(frozen=True)
class ProcessCache:
    """One cache of the process: ``name`` ("module: what"), ``kind`` ("values" or "compiled"),
    ``clear`` (empties it) and ``size`` (its number of entries now, or None)."""

    name: str
    kind: str
    clear: Callable[[], None]
    size: Callable[[], int | None]


_REGISTRY: dict[str, ProcessCache] = {}


def register(name: str, clear: Callable[[], None], size: Callable[[], int | None] = lambda: None, *,
             kind: str = "values") -> None:
    """Add a cache to the list (a module's dict, list or counter): ``clear`` empties it."""
    if kind not in ("values", "compiled"):
        raise ValueError(f"kind must be 'values' or 'compiled', got {kind!r}")
    _REGISTRY[name] = ProcessCache(name, kind, clear, size)


def memoized(name: str, maxsize: int | None = 128, *, kind: str = "values"):
    """``functools.lru_cache(maxsize)`` registered under ``name`` (the decorator of every
    memoized function of the package)."""

    def wrap(f):
        cached = functools.lru_cache(maxsize=maxsize)(f)
        register(name, cached.cache_clear, lambda: cached.cache_info().currsize, kind=kind)
        return cached

    return wrap


def process_caches() -> tuple[ProcessCache, ...]:
    """Every registered cache of the modules imported so far, by name."""
    return tuple(_REGISTRY[k] for k in sorted(_REGISTRY))


def clear_caches(*, compiled: bool = False) -> tuple[str, ...]:
    """Empty every cache of values (and, with ``compiled``, the bindings of compiled code);
    returns the names cleared.  The results of later calls are the same (computed anew)."""
    out = []
    for c in process_caches():
        if c.kind == "values" or compiled:
            c.clear()
            out.append(c.name)
    return tuple(out)
