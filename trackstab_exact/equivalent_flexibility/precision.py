"""Working precision of python-flint and the raise-and-retry loop of the ball path."""

from __future__ import annotations

import contextlib
import math

import flint

from .errors import NeedPrecision


_LOG2_10 = math.log2(10)


@contextlib.contextmanager
def working_precision(bits: int):
    """Context manager setting ``flint.ctx.prec`` to ``bits`` and restoring it afterwards."""
    old = flint.ctx.prec
    flint.ctx.prec = int(bits)
    try:
        yield
    finally:
        flint.ctx.prec = old


def _target_bits(digits: int) -> int:
    return int(math.ceil(digits * _LOG2_10)) + 2


def precision_loop(attempt, digits, maxprec, prec0=None):
    """Run ``attempt(prec)`` with increasing precision until it returns a result."""
    bits = _target_bits(digits)
    prec = prec0 or (bits + 32)
    last = None
    while True:
        with working_precision(prec):
            try:
                return attempt(prec, bits)
            except NeedPrecision as e:
                last = e
        if prec >= maxprec:
            raise ValueError(
                f"could not reach {digits} digits within maxprec={maxprec} bits "
                "(result zero to within its enclosure, or the input is ill-posed at this precision)")
        nxt = 2 * prec
        if last is not None and last.bits:
            nxt = max(nxt, last.bits)
        prec = min(nxt, maxprec)
