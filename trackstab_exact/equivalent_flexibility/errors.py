"""Errors of the evaluation of K."""

from __future__ import annotations




class PoleOnRealAxisError(ValueError):
    """A pole of d2/d3 lies on the real p-axis within its enclosure (K undefined without a rule).

    Pass ``radiation=True`` for the limit of vanishing positive damping.
    """


class NeedPrecision(Exception):
    """Internal: retry at a higher working precision (optionally with a bit-count hint)."""

    def __init__(self, bits=None):
        super().__init__(bits)
        self.bits = bits
