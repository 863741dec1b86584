"""Working precision: the one digits→bits rule, the one cap, the one "raise and retry" helper.

python-flint's precision is process-global (``flint.ctx.prec``); every change of it goes
through :func:`workprec` (python-flint's own ``flint.ctx.workprec``, which restores the old
value on exit, also on an exception).  mpmath's precision is *not* touched: the stages that
compute in mpmath set it themselves with ``mpmath.workprec``/``mpmath.workdps`` (no escalation
loop of the package runs in mpmath, so coupling the two would only slow the ball code down).

Rules
-----
* digits → bits: :func:`bits_for_digits`, ⌈digits · log2 10⌉ + 16 guard bits.
* the cap: :data:`PRECISION_CAP` = 8192 bits for every request up to 64 digits, and
  :func:`precision_cap` = 64·digits + 4096 above (the exact resonance route's rule, which lets
  a 5000-digit request escalate): one formula, ``max(8192, 64·digits + 4096)``.  8192 bits
  suffice for flexibility and Green's sums at up to 64 digits and equal the exact
  route's 64·64 + 4096 at 64 digits, so no default request loses head-room; the keyword is
  ``maxprec`` everywhere (``critical_velocities`` keeps ``max_prec`` as its public spelling).
* retry: :func:`escalate` runs ``attempt(bits)`` inside ``workprec(bits)``; the attempt raises
  :class:`~trackstab_exact.errors.PrecisionNotReached` (optionally with a bit-count hint) when
  this precision does not decide, and the helper multiplies the precision by ``factor`` (at
  least to the hint, at most to the cap).  After a failed attempt *at* the cap it raises
  :class:`~trackstab_exact.errors.PrecisionCapReached` naming the digits, the cap and the last
  reason.

>>> import flint
>>> bits_for_digits(30)
116
>>> precision_cap(30), precision_cap(100)
(8192, 10496)
>>> def attempt(bits):                      # decides only from 200 bits on
...     if bits < 200:
...         raise PrecisionNotReached(reason="sign undecided")
...     return flint.ctx.prec
>>> escalate(attempt, 15, start_bits=64)
256
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TypeVar

import flint
import numpy as np

from trackstab_exact.errors import PrecisionCapReached, PrecisionNotReached

__all__ = ["GUARD_BITS", "PRECISION_CAP", "DIGITS_CAP", "EPS64", "UNIT_ROUNDOFF64", "EPS_LONGDOUBLE",
           "UNIT_ROUNDOFF_LONGDOUBLE", "HAVE_LONGDOUBLE", "bits_for_digits", "precision_cap", "cap_for", "digits_for_rtol", "workprec", "escalate",
           "PrecisionNotReached", "PrecisionCapReached"]

T = TypeVar("T")

#: guard bits added to the bits of the requested decimal digits
GUARD_BITS = 16
#: the default cap of the working precision in bits (for requests up to 64 digits)
PRECISION_CAP = 8192
#: the largest number of significant digits any function accepts
DIGITS_CAP = 5000

#: machine epsilon of float64 (2⁻⁵², numpy's ``finfo(float).eps``) and its unit roundoff (2⁻⁵³)
EPS64 = 2.0 ** -52
UNIT_ROUNDOFF64 = 2.0 ** -53
#: machine epsilon of numpy's longdouble (2⁻⁶³ on x86-64 Linux, 2⁻⁵² where it is float64) and its
#: unit roundoff
EPS_LONGDOUBLE = float(np.finfo(np.longdouble).eps)
UNIT_ROUNDOFF_LONGDOUBLE = EPS_LONGDOUBLE / 2
#: whether numpy's longdouble is wider than float64 here (x86 80-bit): the second float tier of K
HAVE_LONGDOUBLE = EPS_LONGDOUBLE < 1e-17


def bits_for_digits(digits: int) -> int:
    """Working precision in bits for ``digits`` decimal digits: ⌈digits·log2 10⌉ + 16 guard bits.

    >>> bits_for_digits(15)
    66
    """
    return int(math.ceil(digits * math.log2(10))) + GUARD_BITS


def precision_cap(digits: int | None = None) -> int:
    """The default precision cap in bits for a request of ``digits`` digits.

    ``max(PRECISION_CAP, 64·digits + 4096)``: 8192 bits up to 64 digits, then growing like the
    exact resonance route's rule; ``None`` (no digit target) gives :data:`PRECISION_CAP`.
    """
    if digits is None:
        return PRECISION_CAP
    return max(PRECISION_CAP, 64 * int(digits) + 4096)


def digits_for_rtol(rtol: float) -> int:
    """Digits of a ball-arithmetic fallback for a relative tolerance ``rtol`` (3 guard digits).

    >>> digits_for_rtol(1e-10)
    13
    """
    return max(4, int(math.ceil(-math.log10(rtol))) + 3)


def cap_for(maxprec: int | None, digits: int | None) -> int:
    """The cap in bits of a request: ``maxprec`` when given, else :func:`precision_cap` ``(digits)``.

    >>> cap_for(None, 30), cap_for(None, 1000), cap_for(512, 30)
    (8192, 68096, 512)
    """
    return precision_cap(digits) if maxprec is None else int(maxprec)


def workprec(bits: int):
    """Context manager: python-flint's working precision is ``bits`` inside, restored after.

    A thin alias of ``flint.ctx.workprec`` (python-flint ≥ 0.7); mpmath is not changed.

    >>> with workprec(200):
    ...     flint.ctx.prec
    200
    """
    return flint.ctx.workprec(int(bits))


def _cap_message(what, digits, cap, reason, hint) -> str:
    goal = f"{digits} digits" if digits is not None else "a decision"
    msg = f"could not reach {goal} within maxprec={cap} bits"
    if reason:
        msg += f" ({reason})"
    if what:
        msg = f"{what}: {msg}"
    return msg + (f"; {hint}" if hint else "")


def escalate(attempt: Callable[[int], T], digits: int | None, *, start_bits: int | None = None,
             cap: int | None = None, factor: int = 2, what: str = "", hint: str = "") -> T:
    """Run ``attempt(bits)`` at rising working precision until it returns a result.

    Parameters
    ----------
    attempt : callable
        ``attempt(bits)`` is called inside ``workprec(bits)``; it returns the result, or raises
        :class:`~trackstab_exact.errors.PrecisionNotReached` (``bits=`` an optional estimate
        of the precision it needs, ``reason=`` what stayed undecided) to be retried higher.
    digits : int or None
        The requested decimal digits (for the defaults and the message); ``None`` for an exact
        decision without a digit target (then give ``start_bits``).
    start_bits : int, optional
        First precision; default ``bits_for_digits(digits) + 16``.
    cap : int, optional
        Last precision tried; default :func:`precision_cap` ``(digits)``.
    factor : int
        The precision is multiplied by ``factor`` between attempts (at least to the attempt's
        hint, never beyond ``cap``).
    what, hint : str
        Prefix naming the computation, and advice appended to the message at the cap.

    Raises
    ------
    PrecisionCapReached
        ``attempt`` still signalled at ``cap`` bits (a ``ValueError``).
    """
    if start_bits is None:
        if digits is None:
            raise ValueError("escalate: give start_bits when digits is None")
        start_bits = bits_for_digits(digits) + 16
    cap = precision_cap(digits) if cap is None else int(cap)
    bits = min(int(start_bits), cap)
    while True:
        with workprec(bits):
            try:
                return attempt(bits)
            except PrecisionNotReached as signal:
                last = signal
        if bits >= cap:
            raise PrecisionCapReached(_cap_message(what, digits, cap, last.reason, hint),
                                      digits=digits, cap=cap, reason=last.reason)
        bits = min(max(factor * bits, last.bits or 0), cap)
