"""Number types (core): exact conversion of user input and the imaginary unit per type.

Numeric arguments of the public API (α, q, ηM, damping, …) may be ``int``,
``float``, ``str``, ``fractions.Fraction``, mpmath ``mpf``/``mpc`` or python-flint
``fmpz``/``fmpq``/``arb``/``acb``.  Exact inputs (str, int, Fraction, fmpz, fmpq)
are kept exact; a float is read through its shortest decimal repr, so ``0.8``
means 4/5.
"""

from __future__ import annotations

import math
import numbers
from fractions import Fraction

import flint
import mpmath

__all__ = [
    "GaussianRational",
    "imag_unit",
    "to_fraction",
    "to_complex_fraction",
    "to_arb",
    "to_acb",
    "is_exact",
    "real_arg",
    "real_range",
    "shown",
    "fraction_to_fmpq",
    "arb_mid_fraction",
    "arb_mid_mpf",
    "acb_mid_mpc",
    "arb_fraction_bounds",
    "is_terminating",
    "exact_text",
    "short_text",
]


class GaussianRational:
    """Exact complex rational a + b i (a, b Fractions), enough for polynomial algebra."""

    __slots__ = ("re", "im")

    def __init__(self, re=0, im=0):
        if isinstance(re, GaussianRational):
            re, im = re.re, re.im + Fraction(im)
        self.re = Fraction(re)
        self.im = Fraction(im)

    @staticmethod
    def _coerce(x):
        if isinstance(x, GaussianRational):
            return x
        if isinstance(x, (int, Fraction)):
            return GaussianRational(x, 0)
        return NotImplemented

    def __add__(self, o):
        o = self._coerce(o)
        if o is NotImplemented:
            return o
        return GaussianRational(self.re + o.re, self.im + o.im)

    __radd__ = __add__

    def __neg__(self):
        return GaussianRational(-self.re, -self.im)

    def __sub__(self, o):
        o = self._coerce(o)
        if o is NotImplemented:
            return o
        return GaussianRational(self.re - o.re, self.im - o.im)

    def __rsub__(self, o):
        o = self._coerce(o)
        if o is NotImplemented:
            return o
        return o - self

    def __mul__(self, o):
        o = self._coerce(o)
        if o is NotImplemented:
            return o
        return GaussianRational(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)

    __rmul__ = __mul__

    def __truediv__(self, o):
        o = self._coerce(o)
        if o is NotImplemented:
            return o
        n = o.re * o.re + o.im * o.im
        if n == 0:
            raise ZeroDivisionError("GaussianRational division by zero")
        return self * GaussianRational(o.re / n, -o.im / n)

    def __rtruediv__(self, o):
        o = self._coerce(o)
        if o is NotImplemented:
            return o
        return o / self

    def __pow__(self, k):
        if not isinstance(k, int) or k < 0:
            raise TypeError("only non-negative integer powers")
        out = GaussianRational(1)
        base = self
        while k:
            if k & 1:
                out = out * base
            base = base * base
            k >>= 1
        return out

    def conjugate(self):
        return GaussianRational(self.re, -self.im)

    def __eq__(self, o):
        o = self._coerce(o)
        if o is NotImplemented:
            return False
        return self.re == o.re and self.im == o.im

    def __hash__(self):
        return hash((self.re, self.im))

    def __complex__(self):
        return complex(float(self.re), float(self.im))

    def __repr__(self):
        return f"GaussianRational({self.re}, {self.im})"


def shown(x) -> str:
    """How an input value is named in an error message: numpy scalars and ``np.str_`` as the plain
    Python value (``'abc'``, ``-1.0``), not ``np.str_('abc')``."""
    import numpy as np

    if isinstance(x, np.generic):
        x = x.item()
    if isinstance(x, str):
        x = str(x)
    return repr(x)


def imag_unit(*args):
    """The imaginary unit in the number type that ``args`` compute in.

    python-flint (arb/acb/fmpq/fmpz) → ``acb(0, 1)``; mpmath → ``mpc(0, 1)``;
    float, complex or numpy → ``1j``; only exact (int, Fraction, GaussianRational)
    → ``GaussianRational(0, 1)``.
    """
    kind = 0  # 0 exact, 1 float, 2 mpmath, 3 flint ball
    for a in args:
        if isinstance(a, (flint.arb, flint.acb)):
            kind = max(kind, 3)
        elif isinstance(a, (mpmath.mpf, mpmath.mpc)):
            kind = max(kind, 2)
        elif isinstance(a, (bool, int, Fraction, GaussianRational, flint.fmpz, flint.fmpq)):
            continue
        else:
            kind = max(kind, 1)
    if kind == 3:
        return flint.acb(0, 1)
    if kind == 2:
        return mpmath.mpc(0, 1)
    if kind == 1:
        return 1j
    return GaussianRational(0, 1)


def is_exact(x) -> bool:
    return isinstance(x, (int, Fraction, str, flint.fmpz, flint.fmpq)) and not isinstance(x, bool)


def to_fraction(x, name: str = "value") -> Fraction:
    """Convert a real number to an exact Fraction.

    ``str`` is parsed exactly (``"0.8"`` → 4/5, ``"1e-10"``, ``"4/5"``); a float goes
    through its shortest repr; mpmath and arb numbers through their decimal string at the
    current working precision (arb: its midpoint).  NaN, infinities and non-real input raise a
    ``ValueError`` naming ``name``.
    """
    if isinstance(x, bool):
        raise ValueError(f"{name}: expected a number, got a bool")
    if isinstance(x, Fraction):
        return x
    if isinstance(x, int):
        return Fraction(x)
    if isinstance(x, flint.fmpz):
        return Fraction(int(x))
    if isinstance(x, flint.fmpq):
        return Fraction(int(x.p), int(x.q))
    if isinstance(x, str):
        s = x.strip().replace("_", "")
        try:
            f = Fraction(s)
        except (ValueError, ZeroDivisionError):
            raise ValueError(f"{name}: cannot read {shown(x)} as a real number") from None
        return f
    if isinstance(x, float):
        if not math.isfinite(x):
            raise ValueError(f"{name} must be finite, got {shown(x)}")
        return Fraction(repr(float(x)))  # float(): numpy scalars print as np.float64(...)
    if isinstance(x, mpmath.mpf):
        if not mpmath.isfinite(x):
            raise ValueError(f"{name} must be finite, got {x}")
        return Fraction(mpmath.nstr(x, mpmath.mp.dps, min_fixed=-math.inf, max_fixed=math.inf)) if x else Fraction(0)
    if isinstance(x, flint.arb):
        if not x.is_finite():
            raise ValueError(f"{name} must be finite, got {x}")
        return Fraction(x.mid().str(flint.ctx.dps, radius=False, more=False))
    if isinstance(x, (complex, mpmath.mpc, flint.acb)):
        if not x.imag == 0:
            raise ValueError(f"{name} must be real, got {x}")
        return to_fraction(x.real, name)
    if isinstance(x, numbers.Real):  # numpy scalars and the like
        return to_fraction(float(x), name)
    raise ValueError(f"{name}: unsupported number type {type(x).__name__}")


def to_complex_fraction(x, name: str = "value") -> GaussianRational:
    """Exact complex value: real input via :func:`to_fraction`, complex via its parts."""
    if isinstance(x, GaussianRational):
        return x
    if isinstance(x, (complex, mpmath.mpc, flint.acb)):
        return GaussianRational(to_fraction(x.real, name + ".real"), to_fraction(x.imag, name + ".imag"))
    if isinstance(x, numbers.Complex) and not isinstance(x, numbers.Real):
        c = complex(x)
        return GaussianRational(to_fraction(c.real, name), to_fraction(c.imag, name))
    return GaussianRational(to_fraction(x, name), 0)


def fraction_to_fmpq(f: Fraction):
    """The exact python-flint rational of a Fraction."""
    return flint.fmpq(f.numerator, f.denominator)


def _dyadic(m, e) -> Fraction:
    m, e = int(m), int(e)
    return Fraction(m * 2 ** e) if e >= 0 else Fraction(m, 2 ** (-e))


def arb_mid_fraction(x) -> Fraction:
    """The midpoint of an arb ball as an exact Fraction.

    >>> import flint
    >>> arb_mid_fraction(flint.arb("0.375"))
    Fraction(3, 8)
    """
    return _dyadic(*x.mid().man_exp())


def arb_mid_mpf(x, *, exact: bool = False):
    """The midpoint of an arb as an mpmath number, read from its binary mantissa and exponent (no
    decimal string, so no limit on the digits): rounded to mpmath's working precision, or with
    ``exact`` at the precision it needs.

    >>> arb_mid_mpf(flint.arb(1) / 3) == mpmath.mpf(1) / 3
    True
    """
    m, e = x.mid().man_exp()
    m, e = int(m), int(e)
    if exact:
        with mpmath.workprec(max(53, m.bit_length() + 8)):
            return mpmath.ldexp(mpmath.mpf(m), e)
    return mpmath.ldexp(mpmath.mpf(m), e)


def acb_mid_mpc(z, *, exact: bool = False):
    """The midpoint of an acb as an mpmath mpc (as :func:`arb_mid_mpf`, part by part)."""
    return mpmath.mpc(arb_mid_mpf(z.real, exact=exact), arb_mid_mpf(z.imag, exact=exact))


def arb_fraction_bounds(x) -> tuple[Fraction, Fraction]:
    """The exact rational end points (mid − rad, mid + rad) of an arb ball.

    >>> import flint
    >>> lo, hi = arb_fraction_bounds(flint.arb(1, 0.25))     # the radius is rounded up
    >>> lo <= Fraction(3, 4) < Fraction(5, 4) <= hi
    True
    """
    mid = arb_mid_fraction(x)
    rad = _dyadic(*x.rad().man_exp())
    return mid - rad, mid + rad


def _fraction_to_arb(f: Fraction):
    return flint.arb(fraction_to_fmpq(f))


def to_arb(x, name: str = "value"):
    """Convert to a python-flint ``arb`` at the current ``flint.ctx.prec``.

    Exact inputs become balls of the exact rational (tight at the working precision);
    an ``arb`` passes through unchanged (its radius is kept).
    """
    if isinstance(x, flint.arb):
        return x
    return _fraction_to_arb(to_fraction(x, name))


def to_acb(x, name: str = "value"):
    """Convert to a python-flint ``acb`` (complex allowed)."""
    if isinstance(x, flint.acb):
        return x
    if isinstance(x, flint.arb):
        return flint.acb(x)
    g = to_complex_fraction(x, name)
    return flint.acb(_fraction_to_arb(g.re), _fraction_to_arb(g.im))


def real_arg(x, name: str, *, positive: bool = False, nonnegative: bool = False) -> Fraction:
    """Validate a real scalar argument and return it as an exact Fraction.

    Raises ``ValueError`` naming ``name`` for NaN/inf, non-real input, or the wrong sign.
    """
    f = to_fraction(x, name)
    if positive and f <= 0:
        raise ValueError(f"{name} must be > 0, got {shown(x)}")
    if nonnegative and f < 0:
        raise ValueError(f"{name} must be >= 0, got {shown(x)}")
    return f


def real_range(r, name: str, *, positive: bool = False) -> tuple[Fraction, Fraction]:
    """Validate a (lo, hi) range with lo < hi; returns exact Fractions."""
    try:
        lo, hi = r
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pair (lo, hi), got {r!r}") from None
    lo = real_arg(lo, f"{name}[0]", positive=positive)
    hi = real_arg(hi, f"{name}[1]", positive=positive)
    if not lo < hi:
        raise ValueError(f"{name} is empty: need lo < hi, got ({lo}, {hi})")
    return lo, hi


# ------------------------------------------------------------------ exact text of fractions
def is_terminating(f: Fraction) -> bool:
    """True when the fraction has a finite decimal expansion (denominator 2^a 5^b)."""
    d = f.denominator
    while d % 2 == 0:
        d //= 2
    while d % 5 == 0:
        d //= 5
    return d == 1


def _decimal(f: Fraction) -> str:
    """The exact decimal string of a terminating fraction (``Fraction(3, 5)`` → ``"0.6"``)."""
    sign = "-" if f < 0 else ""
    f = abs(f)
    k = 0
    while (f * 10 ** k).denominator != 1:
        k += 1
    n = f.numerator * 10 ** k // f.denominator
    if k == 0:
        return f"{sign}{n}"
    s = str(n).rjust(k + 1, "0")
    out = f"{s[:-k]}.{s[-k:]}".rstrip("0").rstrip(".")
    if len(out) > 24:  # long decimals in scientific notation, still exact
        digits = str(n).rstrip("0")
        exp = len(str(n)) - 1 - k
        mant = digits[0] + ("." + digits[1:] if len(digits) > 1 else "")
        out = f"{mant}e{exp}"
    return sign + out


def exact_text(f: Fraction) -> str:
    """Exact text of a parameter: a decimal when it terminates (``0.6``), else ``p/q``.

    >>> exact_text(Fraction(3, 5)), exact_text(Fraction(1, 3))
    ('0.6', '1/3')
    """
    if f.denominator == 1:
        return str(f.numerator)
    if is_terminating(f):
        s = f"{float(f):.15g}"
        return s if Fraction(s) == f else _decimal(f)
    return f"{f.numerator}/{f.denominator}"


def short_text(f, sig: int = 7) -> str:
    """A short decimal for display (≤ ``sig`` significant digits; exact values print exactly).

    >>> short_text(Fraction(3, 5)), short_text(Fraction(416666666666666666666666666667, 10**30))
    ('0.6', '0.4166667')
    """
    f = Fraction(f)
    s = f"{float(f):.{sig}g}"
    return s.replace("e-0", "e-").replace("e+0", "e+").replace("e+", "e")
