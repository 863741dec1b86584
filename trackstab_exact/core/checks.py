"""Argument checks shared by every public function: one rule each, one-line messages naming the
argument.

* :func:`check_params` — a :class:`~trackstab_exact.params.TrackParams`, statically stable
  (not buckled) unless ``stable=False``.
* :func:`check_digits` — an integer (``int``, numpy integer or any ``numbers.Integral``; not a
  bool, not a float even if integral: ``15.0`` is refused, so a typo never passes silently)
  with ``1 <= digits <= DIGITS_CAP`` (5000, the exact resonance route's bound; 5000 digits need
  16 626 bits, within :func:`~trackstab_exact.core.precision.precision_cap` (5000) = 324 096);
  ``allow_none=True`` where ``None`` selects the float mode.
* :func:`positive` — a real number > 0, returned as an exact Fraction.
* :func:`check_alpha` — a velocity ratio α > 0 (exact Fraction), optionally at most ``maximum``.

>>> from trackstab_exact import TrackParams
>>> check_digits(30)
30
>>> check_digits(15.0)
Traceback (most recent call last):
...
ValueError: digits must be an integer between 1 and 5000, got 15.0
>>> positive("1e-4", "a")
Fraction(1, 10000)
>>> check_alpha(3, maximum=2, where="the instability analysis")
Traceback (most recent call last):
...
ValueError: alpha = 3 is above the supported α ≤ 2 of the instability analysis
"""

from __future__ import annotations

import numbers
from fractions import Fraction

from trackstab_exact.core.numbers import real_arg
from trackstab_exact.params import TrackParams

__all__ = ["DIGITS_CAP", "check_params", "check_digits", "check_rtol", "positive", "check_alpha"]

#: the largest number of significant digits any function accepts
DIGITS_CAP = 5000


def check_params(params, *, stable: bool = True) -> TrackParams:
    """``params`` if it is a TrackParams (ValueError naming ``params`` otherwise).

    With ``stable`` (default) also refuse buckled parameters
    (:func:`~trackstab_exact.guards.require_static_stability`, a ``BucklingError``).
    """
    if not isinstance(params, TrackParams):
        raise ValueError(f"params must be a TrackParams, got {type(params).__name__}")
    if stable:
        from trackstab_exact.guards import require_static_stability  # guards uses these checks
        require_static_stability(params)
    return params


def check_digits(digits, *, allow_none: bool = False, cap: int = DIGITS_CAP) -> int | None:
    """``digits`` as an int with ``1 <= digits <= cap`` (``None`` passes if ``allow_none``)."""
    if digits is None and allow_none:
        return None
    if isinstance(digits, bool) or not isinstance(digits, numbers.Integral) or not 1 <= digits <= cap:
        alt = " or None" if allow_none else ""
        raise ValueError(f"digits must be an integer between 1 and {cap}{alt}, got {digits!r}")
    return int(digits)


def positive(x, name: str) -> Fraction:
    """A real ``x`` > 0 as an exact Fraction (ValueError naming ``name`` otherwise)."""
    return real_arg(x, name, positive=True)


def check_alpha(alpha, name: str = "alpha", *, maximum=None, where: str = "", hint: str = "") -> Fraction:
    """A velocity ratio α > 0 as an exact Fraction, at most ``maximum`` if given.

    The message above ``maximum`` names the limit, ``where`` it applies and ``hint`` (what to use
    instead).
    """
    a = positive(alpha, name)
    if maximum is not None and a > maximum:
        place = f" of {where}" if where else ""
        raise ValueError(f"{name} = {float(a):g} is above the supported α ≤ {maximum}{place}"
                         + (f"; {hint}" if hint else ""))
    return a


def check_rtol(rtol) -> float:
    """A relative tolerance as a float in (0, 1) (ValueError naming ``rtol`` otherwise)."""
    rtol = float(rtol)
    if not 0 < rtol < 1:
        raise ValueError(f"rtol must be in (0, 1), got {rtol!r}")
    return rtol
