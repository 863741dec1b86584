"""Every error and warning class of the package, in one place.

The classes defined here are the ones the numerical core, the guards and the resonance stage
raise.  The others still live in their stage; ``trackstab_exact.errors.<Name>`` already gives the
same class object for them (a lazy re-export, identity kept), and moving one here is a one-line
change in its stage: cut the class into this file, delete its row from ``_ELSEWHERE`` below and
import it back (``from trackstab_exact.errors import PoleOnRealAxisError``).

==========================  ===========================  ==============================================
class                       base                         raised when / defined in
==========================  ===========================  ==============================================
PrecisionNotReached         Exception                    internal signal: an attempt at one working
                                                         precision could not decide; retry higher
                                                         (:func:`~trackstab_exact.core.precision.escalate`)
PrecisionCapReached         ValueError, RuntimeError     the precision cap was reached before the
                                                         requested digits (names cap and digits)
BucklingError               ValueError                   ηN at or beyond the static buckling load
AccuracyWarning             UserWarning                  a discretization step is too coarse
ResonanceCountError         RuntimeError                 the resonance algebra found a count other than
                                                         1, 3, 5 or a non-alternating sequence
DegenerateResonanceError    ResonanceCountError          non-generic parameters (triple root, two
                                                         resonances at one α)
PoleOnRealAxisError         ValueError                   flexibility.py (to move here)
OnStabilityBoundary         ValueError                   instability.py (to move here)
IncompleteResultError       RuntimeError                 instability.py (to move here)
CrossingNotCertified        ArithmeticError              level_crossing.py (to move here)
AtlasIncompleteError        RuntimeError                 atlas/run.py (to move here)
AtlasStoreError             ValueError                   atlas/store.py (to move here)
==========================  ===========================  ==============================================

(``flexibility._NeedPrecision`` and ``resonance``'s former ``_Undecided`` are the internal signal
:class:`PrecisionNotReached`; flexibility aliases it with ``_NeedPrecision = PrecisionNotReached``.)

>>> from trackstab_exact import errors
>>> issubclass(errors.PrecisionCapReached, ValueError)
True
>>> errors.PoleOnRealAxisError.__module__        # still defined in its stage, same object
'trackstab_exact.flexibility'
"""

from __future__ import annotations

import importlib

__all__ = [
    "PrecisionNotReached",
    "PrecisionCapReached",
    "BucklingError",
    "AccuracyWarning",
    "ResonanceCountError",
    "DegenerateResonanceError",
    "PoleOnRealAxisError",
    "OnStabilityBoundary",
    "IncompleteResultError",
    "CrossingNotCertified",
    "AtlasIncompleteError",
    "AtlasStoreError",
]


class PrecisionNotReached(Exception):
    """Internal signal: this working precision could not decide; retry at a higher one.

    Parameters
    ----------
    bits : int, optional
        A hint: the precision (bits) the attempt estimates it needs; the next attempt uses at
        least this many.
    reason : str
        What could not be decided (a sign, a rounding, a separation); quoted when the cap is hit.
    """

    def __init__(self, bits: int | None = None, reason: str = ""):
        super().__init__(reason or (f"needs {bits} bits" if bits else "needs more precision"))
        self.bits = bits
        self.reason = reason


class PrecisionCapReached(ValueError, RuntimeError):
    """The precision cap was reached before the requested digits were obtained.

    A ``ValueError`` (the request cannot be met with this cap: raise ``maxprec`` or ask fewer
    digits) and a ``RuntimeError`` (what ``critical_velocities`` raised before, kept for callers
    that catch it).  ``digits``, ``cap`` and ``reason`` say which request, which cap and what
    stayed undecided.
    """

    def __init__(self, message: str, *, digits=None, cap=None, reason: str = ""):
        super().__init__(message)
        self.digits = digits
        self.cap = cap
        self.reason = reason


class BucklingError(ValueError):
    """The axial compression ηN is at or beyond the static buckling load of the track."""


class AccuracyWarning(UserWarning):
    """A discretization step (Δτ, dq, q_max, …) is too coarse for the requested accuracy."""


class ResonanceCountError(RuntimeError):
    """The algebra found a number of resonances other than 1, 3, 5, or they do not alternate.

    ``details`` holds the pairs found (list of dicts) and the reason.
    """

    def __init__(self, message: str, details: dict):
        super().__init__(message)
        self.details = details


class DegenerateResonanceError(ResonanceCountError):
    """Non-generic parameters: a triple root of d3st, or two resonances at the same α."""


#: error classes still defined in their stage: name → module (lazy re-export, same object)
_ELSEWHERE = {
    "PoleOnRealAxisError": "trackstab_exact.flexibility",
    "OnStabilityBoundary": "trackstab_exact.instability",
    "IncompleteResultError": "trackstab_exact.instability",
    "CrossingNotCertified": "trackstab_exact.level_crossing",
    "AtlasIncompleteError": "trackstab_exact.parameter_atlas.run",
    "AtlasStoreError": "trackstab_exact.parameter_atlas.store",
}


def __getattr__(name):
    if name in _ELSEWHERE:
        return getattr(importlib.import_module(_ELSEWHERE[name]), name)
    raise AttributeError(f"module 'trackstab_exact.errors' has no attribute {name!r}")
