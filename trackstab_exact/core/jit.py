"""Compiled code (numba): whether it is used, where it is cached, how a function is compiled.

numba is a dependency, imported at the first compilation, not with the package; with
``TRACKSTAB_NO_JIT=1`` in the environment (or without numba) nothing is compiled and the same
functions run as plain Python/numpy.  Compiled code is cached on disk in
``$TRACKSTAB_NUMBA_CACHE`` (default ``~/.cache/trackstab_exact/numba``), in a directory named by a
hash of the sources it comes from and of the numba version (numba itself checks only the defining
file's time stamp, so a changed callee in another file would otherwise load stale code).

>>> import os
>>> cache_dir("0.0", [__file__]).startswith(os.environ.get("TRACKSTAB_NUMBA_CACHE") or os.path.expanduser("~"))
True
"""

from __future__ import annotations

import hashlib
import importlib.util
import os

#: whether compiled code is used (numba installed and ``TRACKSTAB_NO_JIT`` not set)
AVAILABLE = not os.environ.get("TRACKSTAB_NO_JIT") and importlib.util.find_spec("numba") is not None


def cache_dir(version: str, sources) -> str:
    """The cache directory of code compiled from the files ``sources`` by numba ``version``."""
    h = hashlib.sha256(version.encode())
    for f in sources:
        with open(f, "rb") as fh:
            h.update(fh.read())
    base = os.environ.get("TRACKSTAB_NUMBA_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "trackstab_exact", "numba")
    return os.path.join(base, h.hexdigest()[:16])


def compiled(f, sources=None):
    """``f`` compiled by numba (nopython, numpy's floating-point error model, no GIL), its code
    cached under :func:`cache_dir` of ``sources`` (None: not cached, e.g. a callee that is
    compiled into its cached callers).  Imports numba; call only when :data:`AVAILABLE`."""
    import numba
    saved = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = cache_dir(numba.__version__, sources) if sources else saved
    try:  # (numba reads CACHE_DIR once, when the dispatcher's cache is made)
        return numba.njit(cache=sources is not None, nogil=True, error_model="numpy")(f)
    finally:
        numba.config.CACHE_DIR = saved
