"""A content-hashed result cache for long computations (figures, sweeps).

The key of a call is a SHA-256 of the function's qualified name, the ``repr`` of its
arguments (``TrackParams`` and Fractions have exact, stable reprs; precision is an argument),
the package version and a digest of the package's source files, so a code change invalidates
old entries.  Entries are pickles in ``$TRACKSTAB_CACHE`` or ``./.trackstab_cache`` — delete the
folder at any time.
"""

from __future__ import annotations

import hashlib
import os
import pickle
from pathlib import Path

from trackstab_exact.core.caches import memoized

__all__ = ["cached_call", "cache_dir", "source_digest"]

_NOT_KEYED = ("executor", "progress")


def cache_dir() -> Path:
    return Path(os.environ.get("TRACKSTAB_CACHE", Path.cwd() / ".trackstab_cache"))


@memoized("cache: digest of the sources", maxsize=1)
def source_digest() -> str:
    """Digest of every .py file of the installed package (part of each cache key)."""
    root = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for f in sorted(root.rglob("*.py")):
        h.update(str(f.relative_to(root)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


def _key(func, args, kwargs) -> str:
    from trackstab_exact.version import __version__

    keyed = {k: v for k, v in sorted(kwargs.items()) if k not in _NOT_KEYED}
    text = "|".join([f"{func.__module__}.{func.__qualname__}", repr(args), repr(keyed),
                     __version__, source_digest()])
    return hashlib.sha256(text.encode()).hexdigest()


def cached_call(func, *args, use_cache: bool = True, directory=None, **kwargs):
    """``func(*args, **kwargs)``, read from / written to the cache.

    Arguments named ``executor`` or ``progress`` do not enter the key (they do not change
    the result).  ``use_cache=False`` computes afresh and overwrites the entry.

    Examples
    --------
    A second call with the same arguments reads the stored result (here in a temporary folder):

    >>> import tempfile
    >>> from trackstab_exact import TrackParams, critical_velocities
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> with tempfile.TemporaryDirectory() as d:
    ...     first = cached_call(critical_velocities, P, 20, directory=d)
    ...     stored = sorted(p.suffix for p in Path(d).iterdir())
    ...     again = cached_call(critical_velocities, P, 20, directory=d)
    >>> stored, again == first
    (['.pkl'], True)
    """
    d = Path(directory) if directory is not None else cache_dir()
    path = d / f"{_key(func, args, kwargs)}.pkl"
    if use_cache and path.exists():
        try:
            with path.open("rb") as fh:
                return pickle.load(fh)
        except Exception:  # a corrupt or incompatible entry: recompute
            pass
    result = func(*args, **kwargs)
    d.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".tmp{os.getpid()}")
    with tmp.open("wb") as fh:
        pickle.dump(result, fh)
    tmp.replace(path)
    return result
