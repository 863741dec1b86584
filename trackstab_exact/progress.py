"""When progress bars are drawn: off by default in library calls, on in the CLI and ``make figures``.

Every public function with a ``progress`` argument takes ``None`` (the default) to mean "the
session default", which is off unless :func:`set_progress_default` turned it on (the
``trackstab`` command line and ``scripts/figures.py`` do).  ``True``/``False`` choose explicitly.
Bars are only ever written to a terminal: when ``sys.stderr`` is not a TTY (a log file, a pipe,
a notebook's captured stream) they are suppressed.

>>> resolve(False)
False
>>> with progress_default(True):
...     resolve(None) == _stderr_is_terminal()
True
"""

from __future__ import annotations

import contextlib
import sys

__all__ = ["set_progress_default", "progress_default", "resolve"]

_DEFAULT = False


def set_progress_default(flag: bool) -> None:
    """Turn progress bars on or off for every later call that leaves ``progress=None``."""
    global _DEFAULT
    _DEFAULT = bool(flag)


@contextlib.contextmanager
def progress_default(flag: bool):
    """Context manager form of :func:`set_progress_default` (restores the previous default)."""
    global _DEFAULT
    old = _DEFAULT
    _DEFAULT = bool(flag)
    try:
        yield
    finally:
        _DEFAULT = old


def _stderr_is_terminal() -> bool:
    try:
        return bool(sys.stderr.isatty())
    except (AttributeError, ValueError):
        return False


def resolve(progress) -> bool:
    """The effective flag: ``None`` → the session default; never True when stderr is not a TTY."""
    flag = _DEFAULT if progress is None else bool(progress)
    return flag and _stderr_is_terminal()
