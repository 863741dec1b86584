"""Double-double arithmetic (a value as an unevaluated sum hi + lo of two float64), real and
complex, in plain scalar code that numba compiles (:mod:`trackstab_exact.core.jit`).

The algorithms are the accurate ones of Joldes, Muller & Popescu, "Tight and rigorous error
bounds for basic building blocks of double-word arithmetic", ACM TOMS 44 (2017): ``dd_add``
(their Alg. 6, relative error ≤ 3u² + 13u³), ``dd_mul`` (Alg. 10 without FMA: Dekker's exact
product, ≤ 7u²), ``dd_mul_d`` (a double-double times a float64, Alg. 9 form, ≤ 2u²),
``dd_div`` (three quotient digits, each remainder exact to the double-double's accuracy); u = 2⁻⁵³.
Complex values are 4-tuples (re hi, re lo, im hi, im lo); their products and quotients compose
the real ones, so one complex operation errs by less than :data:`EPS_DD` (= 2⁻⁹⁶ ≈ 1.3e-29,
far above the few tens of u² the compositions need) relative to the size of its result's parts —
the unit roundoff the error formulas of the double-double tier of K use.

>>> s = dd_add(1.0, 0.0, 1e-30, 0.0)
>>> s == (1.0, 1e-30)
True
>>> h, l = dd_div(1.0, 0.0, 3.0, 0.0)
>>> abs((h - 1 / 3) + l) < 1e-16 and h == 1 / 3
True
"""

from __future__ import annotations

import math

#: the unit roundoff of one complex double-double operation used in error bounds (see above)
EPS_DD = 2.0 ** -96

_SPLITTER = 134217729.0  # 2^27 + 1 (Veltkamp's split of a float64 into two 26-bit halves)


def two_sum(a, b):
    """s + e = a + b exactly (Knuth)."""
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def fast_two_sum(a, b):
    """s + e = a + b exactly, for |a| ≥ |b| (Dekker)."""
    s = a + b
    return s, b - (s - a)


def _split(a):
    t = _SPLITTER * a
    hi = t - (t - a)
    return hi, a - hi


def two_prod(a, b):
    """p + e = a·b exactly (Dekker's product, no FMA; |a|, |b| well inside the float range)."""
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def dd_add(ah, al, bh, bl):
    """(ah + al) + (bh + bl) as a double-double (accurate addition)."""
    sh, sl = two_sum(ah, bh)
    th, tl = two_sum(al, bl)
    vh, vl = fast_two_sum(sh, sl + th)
    return fast_two_sum(vh, tl + vl)


def dd_mul(ah, al, bh, bl):
    """(ah + al)·(bh + bl) as a double-double."""
    ch, cl1 = two_prod(ah, bh)
    return fast_two_sum(ch, cl1 + (ah * bl + al * bh))


def dd_mul_d(ah, al, b):
    """(ah + al)·b for a float64 b, as a double-double."""
    ch, cl1 = two_prod(ah, b)
    th, tl1 = fast_two_sum(ch, al * b)
    return fast_two_sum(th, tl1 + cl1)


def dd_div(ah, al, bh, bl):
    """(ah + al)/(bh + bl) as a double-double (three quotient digits); inf/nan when bh = 0."""
    q1 = ah / bh
    if not math.isfinite(q1):
        return q1, 0.0
    ph, pl = dd_mul_d(bh, bl, q1)
    rh, rl = dd_add(ah, al, -ph, -pl)
    q2 = rh / bh
    ph, pl = dd_mul_d(bh, bl, q2)
    rh, rl = dd_add(rh, rl, -ph, -pl)
    qh, ql = fast_two_sum(q1, q2)
    return dd_add(qh, ql, rh / bh, 0.0)


# --------------------------------------------------------------------------- complex (4-tuples)
def c_of(z):
    """A complex float64 as a complex double-double."""
    return (z.real, 0.0, z.imag, 0.0)


def c_load(hi, lo):
    """The complex double-double stored as two complex float64 (hi, lo)."""
    return (hi.real, lo.real, hi.imag, lo.imag)


def c_hi(a):
    """The leading parts (a complex float64 within 2u of the value)."""
    return complex(a[0], a[2])


def c_lo(a):
    return complex(a[1], a[3])


def c_value(a):
    """The value rounded to a complex float64."""
    return complex(a[0] + a[1], a[2] + a[3])


def c_add(a, b):
    r = dd_add(a[0], a[1], b[0], b[1])
    i = dd_add(a[2], a[3], b[2], b[3])
    return (r[0], r[1], i[0], i[1])


def c_sub(a, b):
    r = dd_add(a[0], a[1], -b[0], -b[1])
    i = dd_add(a[2], a[3], -b[2], -b[3])
    return (r[0], r[1], i[0], i[1])


def c_mul(a, b):
    ac = dd_mul(a[0], a[1], b[0], b[1])
    bd = dd_mul(a[2], a[3], b[2], b[3])
    ad = dd_mul(a[0], a[1], b[2], b[3])
    bc = dd_mul(a[2], a[3], b[0], b[1])
    r = dd_add(ac[0], ac[1], -bd[0], -bd[1])
    i = dd_add(ad[0], ad[1], bc[0], bc[1])
    return (r[0], r[1], i[0], i[1])


def c_mul_d(a, x):
    """A complex double-double times a real float64."""
    r = dd_mul_d(a[0], a[1], x)
    i = dd_mul_d(a[2], a[3], x)
    return (r[0], r[1], i[0], i[1])


def c_div(a, b):
    """a / b (by the conjugate: a·b̄ / |b|²); inf/nan parts when b = 0."""
    n = c_mul(a, (b[0], b[1], -b[2], -b[3]))
    rr = dd_mul(b[0], b[1], b[0], b[1])
    ii = dd_mul(b[2], b[3], b[2], b[3])
    d = dd_add(rr[0], rr[1], ii[0], ii[1])
    r = dd_div(n[0], n[1], d[0], d[1])
    i = dd_div(n[2], n[3], d[0], d[1])
    return (r[0], r[1], i[0], i[1])


def c_abs(a):
    """|a| to float64 accuracy (for error bounds)."""
    return abs(c_value(a))


def c_finite(a):
    return math.isfinite(a[0]) and math.isfinite(a[1]) and math.isfinite(a[2]) and math.isfinite(a[3])


#: every function above
FUNCTIONS = ("two_sum", "fast_two_sum", "_split", "two_prod", "dd_add", "dd_mul", "dd_mul_d",
             "dd_div", "c_of", "c_load", "c_hi", "c_lo", "c_value", "c_add", "c_sub", "c_mul",
             "c_mul_d", "c_div", "c_abs", "c_finite")


def compile_functions() -> None:
    """Replace the functions of this module by numba-compiled ones (their callers compile them
    in; not cached on their own).  Call only when :data:`trackstab_exact.core.jit.AVAILABLE`."""
    from . import jit
    g = globals()
    for name in FUNCTIONS:
        if not hasattr(g[name], "py_func"):
            g[name] = jit.compiled(g[name])
