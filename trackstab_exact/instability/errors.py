"""Errors of the instability analysis."""

from __future__ import annotations




class IncompleteResultError(RuntimeError):
    """A result would rest on a piece the code could not resolve: a trace that stalled even in
    ball arithmetic, a scanned point no branch passed, or counts that disagree.  ``partial`` is
    the result as far as it goes (never to be read as complete)."""

    def __init__(self, message, partial=None):
        super().__init__(message)
        self.partial = partial
