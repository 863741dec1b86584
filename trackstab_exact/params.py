"""Dimensionless model parameters (Eqs. 10–15 of the paper) kept as exact rationals.

Sign conventions
----------------
* ``eta_N`` is the axial-force ratio ηN = N / (2√(k_f EI)) (Eq. 14) with N positive in
  **compression** (Fig. 2: a compressive force lowers the beam's bending resistance; the
  term ``−4 ηN p²`` in D1 of Eq. 27).  It may be of either sign.
* ``eta_p, eta_b, eta_f`` are the damping ratios of pads, ballast and foundation (Eq. 13),
  ``≥ 0``.  Functions that need a strictly damped model (residues of K) say so.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from fractions import Fraction

import mpmath

from trackstab_exact.core.numbers import exact_text, is_terminating, short_text, to_fraction
# the physical units (PhysicalScaling, from_physical's result) live in their own module
from trackstab_exact.scaling import (GRAVITY, KMH_PER_MPS, PhysicalScaling, UnitConversion, exact_root,
                                     velocity_conversions)

__all__ = ["TrackParams", "PhysicalScaling", "UnitConversion", "PRESETS", "TABLE2_RANGES", "GRAVITY",
           "KMH_PER_MPS", "exact_text", "short_text", "is_terminating", "exact_root", "velocity_conversions"]

FIELDS = ("mu_s", "mu_b", "kappa_p", "kappa_b", "eta_s", "eta_N", "eta_p", "eta_b", "eta_f")

#: Admissible dimensionless ranges of the paper's Table 2 (with margins).
TABLE2_RANGES = {
    "mu_s": (Fraction(1), Fraction(6)),
    "mu_b": (Fraction(2), Fraction(45)),
    "kappa_p": (Fraction(3, 100), Fraction(42000)),
    "kappa_b": (Fraction(4, 100), Fraction(6000)),
    "eta_s": (Fraction(0), Fraction(70)),
}

_SYMBOLS = {
    "mu_s": "μs", "mu_b": "μb", "kappa_p": "κp", "kappa_b": "κb", "eta_s": "ηs",
    "eta_N": "ηN", "eta_p": "ηp", "eta_b": "ηb", "eta_f": "ηf",
}


def _short_eq(symbol: str, f: Fraction, sig: int = 7) -> str:
    """``symbol=value``, with ``≈`` when the short decimal is not the exact value."""
    s = short_text(f, sig)
    return f"{symbol}={s}" if Fraction(s) == f else f"{symbol}≈{s}"



@dataclass(frozen=True)
class TrackParams:
    """The dimensionless parameters of the beam on a three-layer foundation.

    Parameters
    ----------
    mu_s, mu_b : number
        Sleeper and ballast mass ratios μs = m_s/m, μb = m_b/m (Eq. 12), > 0.
    kappa_p, kappa_b : number
        Pad and ballast stiffness ratios κp = k_p/k_f, κb = k_b/k_f (Eq. 12), > 0.
    eta_s : number
        Ballast shear ratio ηs = k_s/(2√(k_f EI)) (Eq. 14), ≥ 0.
    eta_N : number
        Axial-force ratio ηN = N/(2√(k_f EI)) (Eq. 14), compression positive; any real.
    eta_p, eta_b, eta_f : number
        Damping ratios ηp, ηb, ηf = c/(2√(m k_f)) (Eq. 13), ≥ 0.

    Notes
    -----
    Every value is stored as a :class:`fractions.Fraction`: ``"0.8"``, ``0.8``, ``4/5`` and
    ``Fraction(4, 5)`` all mean 4/5 (a float is read through its shortest repr).
    """

    mu_s: Fraction
    mu_b: Fraction
    kappa_p: Fraction
    kappa_b: Fraction
    eta_s: Fraction = Fraction(0)
    eta_N: Fraction = Fraction(0)
    eta_p: Fraction = Fraction(0)
    eta_b: Fraction = Fraction(0)
    eta_f: Fraction = Fraction(0)

    def __post_init__(self):
        for name in FIELDS:
            value = to_fraction(getattr(self, name), name)
            object.__setattr__(self, name, value)
        for name in ("mu_s", "mu_b"):
            if getattr(self, name) <= 0:
                raise ValueError(f"{name} (mass ratio) must be > 0, got {exact_text(getattr(self, name))}")
        for name in ("kappa_p", "kappa_b"):
            if getattr(self, name) <= 0:
                raise ValueError(f"{name} (stiffness ratio) must be > 0, got {exact_text(getattr(self, name))}")
        if self.eta_s < 0:
            raise ValueError(f"eta_s (ballast shear ratio) must be >= 0, got {exact_text(self.eta_s)}")
        for name in ("eta_p", "eta_b", "eta_f"):
            if getattr(self, name) < 0:
                raise ValueError(
                    f"{name} (damping ratio) must be >= 0, got {exact_text(getattr(self, name))}; "
                    "negative damping is not physical")

    # ------------------------------------------------------------------ access
    def as_tuple(self, convert=None) -> tuple:
        """The nine values in the generated functions' order, optionally converted.

        ``convert`` maps a Fraction to the working number type (e.g. ``float``,
        :func:`trackstab_exact.core.numbers.to_arb`); ``None`` keeps Fractions.
        """
        vals = tuple(getattr(self, n) for n in FIELDS)
        return vals if convert is None else tuple(convert(v) for v in vals)

    def as_dict(self) -> dict:
        return {n: getattr(self, n) for n in FIELDS}

    @property
    def damping(self) -> tuple:
        return (self.eta_p, self.eta_b, self.eta_f)

    @property
    def undamped(self) -> bool:
        return self.eta_p == 0 and self.eta_b == 0 and self.eta_f == 0

    @property
    def kappa_eff(self) -> Fraction:
        """Series stiffness 1/κ_eff = 1/κp + 1/κb + 1 of the three springs.

        Examples
        --------
        >>> TrackParams.preset("case4").kappa_eff
        Fraction(3, 133)
        """
        return 1 / (1 / self.kappa_p + 1 / self.kappa_b + 1)

    def in_table2(self) -> bool:
        """True when μs, μb, κp, κb, ηs lie in the paper's admissible ranges (Table 2).

        Examples
        --------
        >>> TrackParams.preset("case4").in_table2(), TrackParams.preset("case4").with_(mu_s=1000).in_table2()
        (True, False)
        """
        return all(lo <= getattr(self, n) <= hi for n, (lo, hi) in TABLE2_RANGES.items())

    # ---------------------------------------------------------------- variants
    def with_(self, **changes) -> "TrackParams":
        """A copy with some fields changed (validated again).

        Examples
        --------
        >>> print(TrackParams.preset("case4").with_(eta_s=35, kappa_p="0.3"))
        TrackParams(μs=3, μb=10, κp=0.3, κb=0.1, ηs=35, ηN=0, ηp=0, ηb=0, ηf=0)
        """
        bad = set(changes) - set(FIELDS)
        if bad:
            raise ValueError(f"unknown parameter(s) {sorted(bad)}; known: {list(FIELDS)}")
        return dataclasses.replace(self, **changes)

    def with_damping(self, eta) -> "TrackParams":
        """A copy with ηp = ηb = ηf = ``eta`` (the paper's 'equal damping').

        Examples
        --------
        >>> P = TrackParams.preset("case4").with_damping("1e-2")
        >>> P.damping, P.undamped, P.undamped_copy().undamped
        ((Fraction(1, 100), Fraction(1, 100), Fraction(1, 100)), False, True)
        """
        e = to_fraction(eta, "eta")
        if e < 0:
            raise ValueError(f"eta (damping ratio) must be >= 0, got {exact_text(e)}")
        return self.with_(eta_p=e, eta_b=e, eta_f=e)

    def undamped_copy(self) -> "TrackParams":
        return self.with_damping(0)

    # ------------------------------------------------------------------ output
    def __str__(self) -> str:
        return "TrackParams(" + ", ".join(_short_eq(_SYMBOLS[n], getattr(self, n)) for n in FIELDS) + ")"

    def __repr__(self) -> str:
        return "TrackParams(" + ", ".join(f"{n}={exact_text(getattr(self, n))!r}" for n in FIELDS) + ")"

    def to_records(self) -> list[dict]:
        return [{"parameter": n, "symbol": _SYMBOLS[n], "value": float(getattr(self, n)),
                 "exact": exact_text(getattr(self, n))} for n in FIELDS]

    # ------------------------------------------------------------ constructors
    @classmethod
    def preset(cls, name: str) -> "TrackParams":
        """A named parameter set from the paper.

        ``"track"``: the real track of Sec. 5.2 (from the paper's ref. [73]) with its own
        damping ηp = 2.2e-3, ηb = 1.8e-3, ηf = 0.9e-3.
        ``"case1"`` … ``"case4"``: Table 3 (μs, μb, κp, κb, ηs), undamped; set the damping
        with :meth:`with_damping`.

        Examples
        --------
        >>> print(TrackParams.preset("case4"))
        TrackParams(μs=3, μb=10, κp=0.03, κb=0.1, ηs=0, ηN=0, ηp=0, ηb=0, ηf=0)
        >>> TrackParams.preset("track").damping
        (Fraction(11, 5000), Fraction(9, 5000), Fraction(9, 10000))
        """
        key = name.strip().lower().replace(" ", "").replace("_", "")
        if key not in PRESETS:
            raise ValueError(f"unknown preset {name!r}; choose from {sorted(PRESETS)}")
        return cls(**PRESETS[key])

    @classmethod
    def preset_names(cls) -> list[str]:
        return list(PRESETS)

    @classmethod
    def from_physical(cls, EI, m, m_s, m_b, k_p, k_b, k_f, k_s=0, c_p=0, c_b=0, c_f=0, N=0,
                      digits: int = 30) -> "PhysicalScaling":
        """Dimensionless parameters from physical inputs (Eqs. 10–15).

        Parameters
        ----------
        EI : bending stiffness [N m²];  m : rail mass per length [kg/m]
        m_s, m_b : distributed sleeper and ballast masses [kg/m]
        k_p, k_b, k_f : pad, ballast, foundation stiffness per length [N/m²]
        k_s : distributed ballast shear stiffness [N]
        c_p, c_b, c_f : damping per length [N s/m²]
        N : axial force [N], compression positive
        digits : significant digits kept for the irrational ratios (ηs, ηN, η's).

        Returns
        -------
        PhysicalScaling
            ``(params, chi, v_ref)`` with χ = (k_f/4EI)^(1/4) [1/m] and
            v_ref = (4 k_f EI/m²)^(1/4) [m/s] (Eq. 10), so that v = α v_ref; its methods convert
            time, frequency, length, deflection, force, mass and stiffness both ways, and
            ``result.to_physical(scaling)`` gives any result in these units.
        """
        vals = {}
        names = dict(EI=EI, m=m, m_s=m_s, m_b=m_b, k_p=k_p, k_b=k_b, k_f=k_f, k_s=k_s,
                     c_p=c_p, c_b=c_b, c_f=c_f, N=N)
        for k, v in names.items():
            vals[k] = to_fraction(v, k)
        for k in ("EI", "m", "k_f"):
            if vals[k] <= 0:
                raise ValueError(f"{k} must be > 0, got {vals[k]}")
        for k in ("m_s", "m_b", "k_p", "k_b"):
            if vals[k] <= 0:
                raise ValueError(f"{k} must be > 0, got {vals[k]}")
        for k in ("k_s", "c_p", "c_b", "c_f"):
            if vals[k] < 0:
                raise ValueError(f"{k} must be >= 0, got {vals[k]}")

        def rnd(x) -> Fraction:
            if x == 0:
                return Fraction(0)
            return Fraction(mpmath.nstr(x, digits, min_fixed=-math.inf, max_fixed=math.inf))

        with mpmath.workdps(digits + 10):
            f = {k: mpmath.mpf(v.numerator) / v.denominator for k, v in vals.items()}
            sq_mkf = mpmath.sqrt(f["m"] * f["k_f"])
            sq_kfEI = mpmath.sqrt(f["k_f"] * f["EI"])
            params = cls(
                mu_s=vals["m_s"] / vals["m"],
                mu_b=vals["m_b"] / vals["m"],
                kappa_p=vals["k_p"] / vals["k_f"],
                kappa_b=vals["k_b"] / vals["k_f"],
                eta_s=rnd(f["k_s"] / (2 * sq_kfEI)),
                eta_N=rnd(f["N"] / (2 * sq_kfEI)),
                eta_p=rnd(f["c_p"] / (2 * sq_mkf)),
                eta_b=rnd(f["c_b"] / (2 * sq_mkf)),
                eta_f=rnd(f["c_f"] / (2 * sq_mkf)),
            )
        return PhysicalScaling.from_inputs(params, vals, digits)


PRESETS: dict[str, dict] = {
    # Sec. 5.2: the real track of ref. [73], with its own damping.
    "track": dict(mu_s="3.8", mu_b=16, kappa_p="0.8", kappa_b="1.8", eta_s="0.7",
                  eta_p="2.2e-3", eta_b="1.8e-3", eta_f="0.9e-3"),
    # Table 3: columns (μs, μb, κp, κb, ηs); undamped by default.
    "case1": dict(mu_s=6, mu_b=35, kappa_p=300, kappa_b=7, eta_s=0),
    "case2": dict(mu_s=6, mu_b=35, kappa_p=30, kappa_b=7, eta_s=0),
    "case3": dict(mu_s=6, mu_b=5, kappa_p="0.03", kappa_b=3, eta_s=0),
    "case4": dict(mu_s=3, mu_b=10, kappa_p="0.03", kappa_b="0.1", eta_s=0),
}
