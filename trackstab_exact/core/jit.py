"""Compiled code (numba): whether it is used, where it is cached, how a function is compiled.

numba is a dependency, imported at the first compilation, not with the package; with
``TRACKSTAB_NO_JIT=1`` in the environment (or without numba) nothing is compiled and the same
functions run as plain Python/numpy.  Compiled code is cached on disk in
``$TRACKSTAB_NUMBA_CACHE`` (default ``~/.cache/trackstab_exact/numba``), in a directory named by a
hash of the sources it comes from and of the numba version (numba itself checks only the defining
file's time stamp, so a changed callee in another file would otherwise load stale code).

The compiled kernels come in one of two forms, the same functions either way: an
*ahead-of-time module* (:func:`load_aot`), a C extension that numba.pycc builds once from the
JIT-compiled functions (:func:`build_aot`, needs a C compiler) and that loads in a millisecond
without importing numba — importing numba and loading its cache take ~0.5 s in every new
process —, or numba's JIT (first use in a process without the module: it compiles or loads
from numba's cache, then builds the module for the next processes).  ``TRACKSTAB_NO_AOT=1``
keeps to the JIT.  The module is built for a generic x86-64/target CPU (portable between
machines that share the cache); its results are bitwise those of the JIT
(``tests/core/test_jit.py``).

>>> import os
>>> cache_dir("0.0", [__file__]).startswith(os.environ.get("TRACKSTAB_NUMBA_CACHE") or os.path.expanduser("~"))
True
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import re
import sys
import sysconfig
import tempfile
import warnings

from trackstab_exact.core.caches import register

#: whether compiled code is used (numba installed and ``TRACKSTAB_NO_JIT`` not set)
AVAILABLE = not os.environ.get("TRACKSTAB_NO_JIT") and importlib.util.find_spec("numba") is not None

#: whether ahead-of-time modules are used where built (``TRACKSTAB_NO_AOT`` not set)
AOT = AVAILABLE and not os.environ.get("TRACKSTAB_NO_AOT")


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


#: said once per process, on stderr, when the kernels are compiled (a cold cache)
COMPILE_NOTICE = ("trackstab_exact: compiling the numerical kernels (numba), once: about a minute; "
                  "later runs load them from {cache}")
_compile_noticed = False


def notice_compilation(cache: str) -> None:
    """Say :data:`COMPILE_NOTICE` on stderr, the first time in this process (a compilation is
    starting: the first call on a cold cache is otherwise a silent minute)."""
    global _compile_noticed
    if _compile_noticed:
        return
    _compile_noticed = True
    print(COMPILE_NOTICE.format(cache=os.path.dirname(cache)), file=sys.stderr, flush=True)


def _numba_cached(f, cache: str) -> bool:
    """Whether numba's cache directory ``cache`` holds an index of ``f`` (it loads, not compiles)."""
    mark = f".{f.__name__}-"
    for _, _, files in os.walk(cache):
        if any(n.endswith(".nbi") and mark in n for n in files):
            return True
    return False


def compiled(f, sources=None):
    """``f`` compiled by numba (nopython, numpy's floating-point error model, no GIL), its code
    cached under :func:`cache_dir` of ``sources`` (None: not cached, e.g. a callee that is
    compiled into its cached callers); :func:`notice_compilation` when that cache does not hold it.
    Imports numba; call only when :data:`AVAILABLE`."""
    import numba
    saved = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = cache_dir(numba.__version__, sources) if sources else saved
    if sources and not _numba_cached(f, numba.config.CACHE_DIR):
        notice_compilation(numba.config.CACHE_DIR)
    try:  # (numba reads CACHE_DIR once, when the dispatcher's cache is made)
        return numba.njit(cache=sources is not None, nogil=True, error_model="numpy")(f)
    finally:
        numba.config.CACHE_DIR = saved


def _aot_key() -> str:
    """What an ahead-of-time module depends on besides its sources: numba's version file (read,
    not imported), numpy's version, this interpreter and platform."""
    import numpy
    spec = importlib.util.find_spec("numba")
    with open(os.path.join(os.path.dirname(spec.origin), "_version.py"), "rb") as fh:
        nb = hashlib.sha256(fh.read()).hexdigest()[:16]
    return f"aot-{nb}-{numpy.__version__}-{sys.version}-{sysconfig.get_config_var('EXT_SUFFIX')}"


def aot_path(name: str, sources) -> str:
    """The file of the ahead-of-time module ``name`` built from ``sources``."""
    return os.path.join(cache_dir(_aot_key(), sources), f"_{name}_aot" + sysconfig.get_config_var("EXT_SUFFIX"))


def load_aot(name: str, sources):
    """The ahead-of-time module ``name`` of ``sources``, imported; None when it is not built (or
    :data:`AOT` is off).  Does not import numba."""
    if not AOT:
        return None
    path = aot_path(name, sources)
    if not os.path.exists(path):
        if not os.path.exists(path + ".failed"):  # the JIT runs, then builds the module
            notice_compilation(os.path.dirname(path))
        return None
    modname = f"_{name}_aot"
    try:
        spec = importlib.util.spec_from_file_location(modname, path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
    except (ImportError, OSError) as exc:  # pragma: no cover - a damaged file: the JIT instead
        warnings.warn(f"the ahead-of-time module {path} does not load ({exc}); numba's JIT is used",
                      RuntimeWarning)
        return None
    return mod


def build_aot(name: str, entries: dict, sources) -> bool:
    """Build the ahead-of-time module ``name`` (once per ``sources``): ``entries`` maps export
    names to JIT-compiled functions that have been called (each with exactly one signature,
    which the export takes); numba.pycc compiles them, their callees compiled in, with numpy's
    floating-point error model as :func:`compiled` uses.  A failure (no C compiler, …) is
    recorded next to the module and not retried, and warned once per cause and process (every
    module fails alike without a compiler); False then (the JIT stays in use)."""
    if not AOT:
        return False
    path = aot_path(name, sources)
    failed = path + ".failed"
    if os.path.exists(path) or os.path.exists(failed):
        return os.path.exists(path)
    try:
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            _pycc_build(f"_{name}_aot", entries, path)
        return True
    except Exception as exc:  # pragma: no cover - depends on the machine's compiler
        try:
            with open(failed, "w") as fh:
                fh.write(f"{type(exc).__name__}: {exc}\n")
        except OSError:
            pass
        _warn_build_failed(name, exc, failed)
        return False


def bind_kernel(name: str, sources, entries: dict, namespace: dict, compile_steps, warm_up) -> bool:
    """Bind the compiled entry points of a kernel module — the one way every kernel is bound.

    From the ahead-of-time module ``name`` of ``sources`` where it is built (:func:`load_aot`);
    else numba's JIT: ``compile_steps()`` compiles the module's steps into ``namespace``,
    ``warm_up()`` calls them once (each entry point gets its one signature), and the
    ahead-of-time module is built from them for the next processes (:func:`build_aot`).
    ``entries`` maps the module's export names to the names they are bound to in ``namespace``
    (the module's globals).  False without numba (:data:`AVAILABLE`): the module's Python
    functions stay in use.
    """
    if not AVAILABLE:
        return False
    aot = load_aot(name, sources)
    if aot is not None:
        for export, bound in entries.items():
            namespace[bound] = getattr(aot, export)
        return True
    compile_steps()
    warm_up()
    build_aot(name, {export: namespace[bound] for export, bound in entries.items()}, sources)
    return True


#: the causes of failed ahead-of-time builds already reported in this process
_REPORTED_FAILURES: set = set()
register("core.jit: ahead-of-time build failures reported", _REPORTED_FAILURES.clear, lambda: len(_REPORTED_FAILURES),
         kind="compiled")


def _warn_build_failed(name: str, exc: Exception, failed: str) -> None:
    """One RuntimeWarning per cause and process: without a C compiler every module fails for
    the same reason, which is said once (each module's full reason is in its ``.failed`` file)."""
    first = re.split(r"(?<=[.;])\s", (str(exc).strip().splitlines() or [""])[0], maxsplit=1)[0]
    cause = f"{type(exc).__name__}: {first}".strip()
    if cause in _REPORTED_FAILURES:
        return
    _REPORTED_FAILURES.add(cause)
    warnings.warn(f"the ahead-of-time module {name} could not be built ({cause}); numba's JIT stays "
                  f"in use (~0.5 s more per new process; not retried while {failed} exists)",
                  RuntimeWarning)


def _pycc_build(modname: str, entries: dict, path: str) -> None:
    """numba.pycc: compile ``entries`` into the extension ``modname`` at ``path`` (built in a
    temporary directory, then moved into place: a concurrent build or load sees all or nothing)."""
    import numba.pycc.compiler as pycc_compiler
    from numba.pycc import CC
    sigs = {}
    for export, fn in entries.items():
        if len(fn.nopython_signatures) != 1:
            raise RuntimeError(f"{export}: {len(fn.nopython_signatures)} signatures, need exactly one")
        sigs[export] = fn.nopython_signatures[0]
    flags_cls = pycc_compiler.Flags

    class _NumpyErrors(flags_cls):  # (pycc has no option for it: its exports would raise on /0)
        def __init__(self, *a, **k):
            super().__init__(*a, **k)
            self.error_model = "numpy"

    with tempfile.TemporaryDirectory(dir=os.path.dirname(path)) as tmp:
        cc = CC(modname)
        cc.output_dir = tmp
        for export, fn in entries.items():
            cc.export(export, sigs[export])(fn.py_func)
        pycc_compiler.Flags = _NumpyErrors
        try:
            cc.compile()
        finally:
            pycc_compiler.Flags = flags_cls
        built = [f for f in os.listdir(tmp) if f.startswith(modname + ".")]
        os.replace(os.path.join(tmp, built[0]), path)
