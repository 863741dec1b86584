"""Every error and warning class of the package, in one place.

Each stage imports the classes it raises from here (``from trackstab_exact.errors import
PoleOnRealAxisError``); the package top re-exports the public ones.

==========================  ===========================  ==============================================
class                       base                         raised when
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
PoleOnRealAxisError         ValueError                   a pole of d2/d3 lies on the real p-axis within
                                                         its enclosure (K needs the radiation rule)
OnStabilityBoundary         ValueError                   the characteristic function vanishes on the
                                                         real q-axis (ηM on an instability line)
IncompleteResultError       RuntimeError                 a result would rest on an unresolved piece
                                                         (``partial``: the result as far as it goes)
CrossingNotCertified        ArithmeticError              the Krawczyk test of a level crossing failed
AtlasIncompleteError        RuntimeError                 atlas chunks failed (rerun resumes)
AtlasStoreError             ValueError                   the store holds another atlas
==========================  ===========================  ==============================================

(The ball path of K and the exact resonance route raise the internal signal
:class:`PrecisionNotReached`; :func:`~trackstab_exact.core.precision.escalate` turns it into a retry.)

>>> from trackstab_exact import errors
>>> issubclass(errors.PrecisionCapReached, ValueError)
True
>>> errors.PoleOnRealAxisError.__module__
'trackstab_exact.errors'
"""

from __future__ import annotations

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



class PoleOnRealAxisError(ValueError):
    """A pole of d2/d3 lies on the real p-axis within its enclosure (K undefined without a rule).

    Pass ``radiation=True`` for the limit of vanishing positive damping.
    """


class OnStabilityBoundary(ValueError):
    """The characteristic function vanishes on the real q-axis (ηM exactly on an instability line)."""


class IncompleteResultError(RuntimeError):
    """A result would rest on a piece the code could not resolve: a trace that stalled even in
    ball arithmetic, a scanned point no branch passed, or counts that disagree.  ``partial`` is
    the result as far as it goes (never to be read as complete)."""

    def __init__(self, message, partial=None):
        super().__init__(message)
        self.partial = partial


class CrossingNotCertified(ArithmeticError):
    """The Krawczyk test failed: no box around the Newton approximation could be proved to hold
    exactly one crossing (a near-tangency of the level and the branch, or a failed Newton)."""


class AtlasIncompleteError(RuntimeError):
    """Some chunks of an atlas could not be computed (their workers kept dying); the rest is in
    the store.  Rerunning the same call on the same store computes only the missing chunks."""


class AtlasStoreError(ValueError):
    """The store exists but was made with other settings, or is not an atlas store."""
