"""Physical units: the scales of the dimensionless model (Eqs. 10–15) and the conversion of every
quantity — velocity, time, frequency, length, deflection, force, mass, stiffness — both ways.

:class:`PhysicalScaling` is what :meth:`~trackstab_exact.params.TrackParams.from_physical` returns;
:meth:`PhysicalScaling.unit_conversions` feeds the results' ``to_physical``
(:func:`trackstab_exact.results.physical_records`).  Every conversion is exact where its scale
is rational for exact inputs, else an mpmath value at the scaling's ``digits + 10``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING, ClassVar, NamedTuple

import mpmath
import numpy as np

from trackstab_exact.core.numbers import exact_text as _text, to_fraction

if TYPE_CHECKING:  # an annotation only: params imports this module
    from trackstab_exact.params import TrackParams

__all__ = ["PhysicalScaling", "UnitConversion", "GRAVITY", "KMH_PER_MPS", "exact_root", "velocity_conversions"]




#: g = 9.81 m/s²: the gravitational acceleration of the load P = M g of a moving mass M
#: (:meth:`PhysicalScaling.weight_of`; the default load of the time series' ``to_physical``).
GRAVITY = Fraction(981, 100)

#: km/h in one m/s.
KMH_PER_MPS = Fraction(18, 5)


class UnitConversion(NamedTuple):
    """One physical column of a dimensionless quantity: physical = ``factor`` × value, or
    ``factor`` / value when ``inverse`` (a wavelength from a wavenumber); ``suffix`` names the
    unit in a column name (``"kmh"`` in ``speed_kmh``)."""

    suffix: str
    factor: object  # Fraction (exact) or mpmath.mpf
    inverse: bool = False


def velocity_conversions(v_ref) -> dict:
    """The conversions of a velocity ratio α for a reference speed ``v_ref`` in m/s (Eq. 10):
    ``{"speed": (v = α v_ref in m/s, v = 3.6 α v_ref in km/h)}``.

    Examples
    --------
    >>> [(c.suffix, c.factor) for c in velocity_conversions(Fraction(800))["speed"]]
    [('mps', Fraction(800, 1)), ('kmh', Fraction(2880, 1))]
    """
    if isinstance(v_ref, Fraction):
        kmh = v_ref * KMH_PER_MPS
    else:
        with mpmath.workdps(max(mpmath.mp.dps, 40)):
            kmh = mpmath.mpf(v_ref) * _mpf(KMH_PER_MPS)
    return {"speed": (UnitConversion("mps", v_ref), UnitConversion("kmh", kmh))}


def _integer_root(k: int, n: int) -> int:
    """⌊k^(1/n)⌋ of an integer k ≥ 0 (Newton's iteration from above, exact)."""
    if k < 2:
        return k
    x = 1 << -(-k.bit_length() // n)
    while True:
        y = ((n - 1) * x + k // x ** (n - 1)) // n
        if y >= x:
            return x
        x = y


def exact_root(f: Fraction, n: int) -> Fraction | None:
    """f^(1/n) of a rational f ≥ 0 when it is rational, else None.

    Examples
    --------
    >>> exact_root(Fraction(1, 10 ** 6), 2), exact_root(Fraction(81, 16), 4), exact_root(Fraction(2), 2)
    (Fraction(1, 1000), Fraction(3, 2), None)
    """
    if f < 0:
        return None
    num, den = _integer_root(f.numerator, n), _integer_root(f.denominator, n)
    return Fraction(num, den) if num ** n == f.numerator and den ** n == f.denominator else None


def _scale_powers(inputs: dict) -> tuple[Fraction, Fraction]:
    """(χ⁴, v_ref⁴) = (k_f/(4EI), 4 k_f EI/m²) of Eq. 10, exact, from the physical inputs."""
    EI, m, k_f = inputs["EI"], inputs["m"], inputs["k_f"]
    return k_f / (4 * EI), 4 * k_f * EI / m ** 2


def _mpf(x) -> mpmath.mpf:
    """An mpf of a Fraction (or of an mpf) at the working precision."""
    if isinstance(x, Fraction):
        return mpmath.mpf(x.numerator) / x.denominator
    return +mpmath.mpf(x)


@dataclass(frozen=True)
class PhysicalScaling:
    """Result of :meth:`TrackParams.from_physical`: unpack as ``params, chi, v_ref``.

    It iterates (and indexes) as the 3-tuple ``(params, chi, v_ref)``; the physical inputs are
    kept in ``inputs`` (exact Fractions, SI) for the conversions below.

    The scales of the dimensionless model (Eqs. 10–15): x − vt = ξ/χ,
    v = α v_ref, t = τ/(χ v_ref) with χ v_ref = √(k_f/m), a frequency ω = q χ v_ref (the time
    factor e^{iqτ} = e^{iωt}), a deflection w = w̃ w_st with w_st = Pχ/(2k_f) for the load P,
    a force F = η̃ P, a mass M = ηM m/χ, a stiffness k = κ k_f/χ.  Every conversion is exact
    (a Fraction) where its scale is rational for exact inputs (√(m/k_f) often is), else an
    mpmath number at ``digits + 10`` digits; arrays give float arrays.

    Attributes
    ----------
    params : TrackParams
    chi : mpmath.mpf
        χ = (k_f/4EI)^(1/4) [1/m] (Eq. 10): x̃ = χ x.
    v_ref : mpmath.mpf
        v_ref = (4 k_f EI/m²)^(1/4) [m/s] (Eq. 10): v = α v_ref.
    inputs : tuple of (name, Fraction)
        EI, m, m_s, … as given (SI).
    digits : int
        The digits of :meth:`TrackParams.from_physical`; conversions work at ``digits + 10``.

    Examples
    --------
    >>> from trackstab_exact import TrackParams
    >>> sc = TrackParams.from_physical(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="48e6", k_b="108e6",
    ...                                k_f="60e6")
    >>> params, chi, v_ref = sc
    >>> round(float(v_ref), 3), round(float(sc.velocity_kmh("0.5")), 2)
    (808.206, 1454.77)
    >>> round(float(sc.eta_M_of_mass(12000)), 4)
    247.4616

    Time, frequency, deflection and force (here √(m/k_f) = 1/1000 s exactly):

    >>> sc.time_s(250), sc.frequency_rad_s("0.5"), round(float(sc.frequency_hz("0.5")), 6)
    (Fraction(1, 4), Fraction(500, 1), 79.577472)
    >>> P = sc.weight_of(10000)                        # 10 t: P = M g = 98100 N
    >>> P, round(float(sc.deflection_mm(1, P)), 6), sc.force_n("0.5", P)
    (Fraction(98100, 1), 1.011499, Fraction(49050, 1))

    The vehicle's parameters (:mod:`trackstab_exact.vehicles`): contact and suspension stiffness
    κ = kχ/k_f, suspension damping ηd = c χ/(2√(m k_f)); each has its inverse.

    >>> round(float(sc.kappa_c_of("1.5e9")), 4), round(float(sc.k_c_of(sc.kappa_c_of("1.5e9"))))
    (30.9327, 1500000000)
    >>> round(float(sc.kappa_s_of("1.2e6")), 6), round(float(sc.eta_d_of("2e4")), 6)
    (0.024746, 0.206218)
    >>> round(float(sc.c_s_of(sc.eta_d_of("2e4"))), 9), round(float(sc.k_s_of(sc.kappa_s_of(1))), 12)
    (20000.0, 1.0)
    """

    params: TrackParams
    chi: mpmath.mpf
    v_ref: mpmath.mpf
    inputs: tuple = field(default=(), compare=False, repr=False)
    digits: int = field(default=30, compare=False, repr=False)

    guarantee: ClassVar[str] = ("none: ηs, ηN and the η's rounded to digits, χ and v_ref mpmath values at "
                                "digits + 10 (the other ratios exact); the unit conversions exact where "
                                "their scale is rational, else mpmath values at digits + 10")

    @classmethod
    def from_inputs(cls, params, inputs: dict, digits: int = 30) -> "PhysicalScaling":
        """The scaling of ``params`` for the physical inputs (name → Fraction, SI; EI, m, k_f
        at least): χ and v_ref of Eq. 10 at ``digits + 10`` digits
        (:meth:`~trackstab_exact.params.TrackParams.from_physical` builds it)."""
        chi4, v4 = _scale_powers(inputs)
        with mpmath.workdps(digits + 10):
            return cls(params, mpmath.root(_mpf(chi4), 4), mpmath.root(_mpf(v4), 4), tuple(inputs.items()), digits)

    def __iter__(self):
        return iter((self.params, self.chi, self.v_ref))

    def __len__(self):
        return 3

    def __getitem__(self, i):
        return (self.params, self.chi, self.v_ref)[i]

    def _prec(self):
        """The working precision of the conversions: ``digits + 10`` digits."""
        return mpmath.workdps(self.digits + 10)

    def _exact(self, name) -> Fraction:
        d = dict(self.inputs)
        if name not in d:
            raise ValueError(f"this PhysicalScaling does not hold {name}; build it with TrackParams.from_physical")
        return d[name]

    def _input(self, name):
        with self._prec():
            return _mpf(self._exact(name))

    def _times(self, value, factor, name, *, inverse=False):
        """``value × factor`` (``factor / value`` when ``inverse``): exact for an exact value and
        factor, else an mpf at the working precision; a float ndarray for an array or list."""
        if isinstance(value, (np.ndarray, list, tuple)):
            a = np.asarray(value, dtype=float)
            with np.errstate(divide="ignore"):
                return float(factor) / a if inverse else a * float(factor)
        with self._prec():  # an mpf value is read at the working precision
            x = to_fraction(value, name)
            if inverse and x == 0:
                raise ValueError(f"{name} must be nonzero")
            if isinstance(factor, Fraction):
                return factor / x if inverse else x * factor
            return factor / _mpf(x) if inverse else _mpf(x) * factor

    def _as_mpf(self, x) -> mpmath.mpf:
        """An exact scale as an mpf at the working precision (an mpf as it is)."""
        if isinstance(x, Fraction):
            with self._prec():
                return _mpf(x)
        return x

    def _reciprocal(self, x):
        """1/x of a scale: exact for a Fraction."""
        if isinstance(x, Fraction):
            return 1 / x
        with self._prec():
            return 1 / x

    def _load(self, load) -> Fraction:
        with self._prec():
            P = to_fraction(load, "load")
        if P <= 0:
            raise ValueError(f"load must be > 0 N, got {_text(P)}")
        return P

    # ------------------------------------------------------------------ the scales
    def _chi_and_rate(self):
        """(χ [1/m], χ v_ref = √(k_f/m) [1/s]): Fractions when they are rational, else mpf."""
        if not self.inputs:
            with self._prec():
                return self.chi, self.chi * self.v_ref
        chi4, v4 = _scale_powers(dict(self.inputs))
        chi = exact_root(chi4, 4)
        rate = exact_root(chi4 * v4, 4)
        with self._prec():
            return (self.chi if chi is None else chi), (self.chi * self.v_ref if rate is None else rate)

    @property
    def time_scale(self):
        """The time of one unit of τ in seconds: 1/(χ v_ref) = √(m/k_f) (τ = χ v_ref t, Eq. 10)."""
        return self._reciprocal(self._chi_and_rate()[1])

    @property
    def frequency_scale(self):
        """The angular frequency of one unit of q in rad/s: χ v_ref = √(k_f/m) (e^{iqτ} = e^{iωt})."""
        return self._chi_and_rate()[1]

    @property
    def length_scale(self):
        """The length of one unit of ξ in metres: 1/χ (ξ = χ(x − vt), Eq. 10)."""
        return self._reciprocal(self._chi_and_rate()[0])

    def _times_scale(self, name):
        """The input ``name`` (exact) times the length scale 1/χ."""
        return self._times(self._exact(name), self.length_scale, name)

    @property
    def mass_scale(self):
        """The mass of one unit of ηM in kg: m/χ (ηM = Mχ/m, Eq. 14)."""
        return self._times_scale("m")

    @property
    def stiffness_scale(self):
        """The stiffness of one unit of κc (or κs) in N/m: k_f/χ (κc = k_c χ/k_f, Eq. 104)."""
        return self._times_scale("k_f")

    def deflection_scale(self, load):
        """The deflection of one unit of w̃ in metres: w_st = Pχ/(2k_f) for the load ``load`` = P [N].

        Examples
        --------
        >>> from trackstab_exact import TrackParams
        >>> sc = TrackParams.from_physical(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="48e6",
        ...                                k_f="60e6", k_b="108e6")
        >>> round(float(sc.deflection_scale(100000)) * 1000, 6)     # mm for P = 100 kN
        1.03109
        """
        P = self._load(load)
        with self._prec():
            return self._times(P, self._reciprocal(2 * self.stiffness_scale), "load")

    # ------------------------------------------------------------------ velocity
    def _kmh_factor(self) -> mpmath.mpf:
        """3.6 v_ref: km/h per unit α."""
        with self._prec():
            return velocity_conversions(self.v_ref)["speed"][1].factor

    def velocity_mps(self, alpha) -> mpmath.mpf:
        """v = α v_ref in m/s (an array gives a float array)."""
        return self._times(alpha, self.v_ref, "alpha")

    def velocity_kmh(self, alpha) -> mpmath.mpf:
        """v = 3.6 α v_ref in km/h (an array gives a float array)."""
        return self._times(alpha, self._kmh_factor(), "alpha")

    def alpha_of(self, v_mps) -> mpmath.mpf:
        """α = v / v_ref for a speed in m/s (an array gives a float array)."""
        return self._times(v_mps, self._reciprocal(self.v_ref), "v")

    def alpha_of_kmh(self, v_kmh) -> mpmath.mpf:
        """α = v / (3.6 v_ref) for a speed in km/h (an array gives a float array).

        Examples
        --------
        >>> from trackstab_exact import TrackParams
        >>> sc = TrackParams.from_physical(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="48e6",
        ...                                k_b="108e6", k_f="60e6")
        >>> round(float(sc.alpha_of_kmh(200)), 10), sc.alpha_of_kmh([0, 200]).round(6).tolist()
        (0.0687393334, [0.0, 0.068739])
        """
        return self._times(v_kmh, self._reciprocal(self._kmh_factor()), "v_kmh")

    def unit_conversions(self, load=None, eta_C=1) -> dict:
        """The physical columns of every dimensionless quantity, for the results' ``to_physical``.

        Parameters
        ----------
        load : number or None
            The load P [N] of the deflections and forces (for a moving mass its weight M g,
            :meth:`weight_of`); None leaves out the quantities that need it.
        eta_C : number
            The force ratio ηC of the result: the load ``load`` is ηC times the unit force, so
            w_st and the unit of force are those of ``load / eta_C``.

        Returns
        -------
        dict
            quantity → tuple of :class:`UnitConversion`: ``speed`` (m/s, km/h), ``time`` (s),
            ``frequency`` (Hz), ``rate`` (1/s), ``length`` (m), ``wavelength`` (m, from a
            wavenumber p: 2π/(pχ)), ``mass`` (kg), ``stiffness`` (N/m) and, with a load,
            ``deflection`` (mm) and ``force`` (N).

        Examples
        --------
        >>> from trackstab_exact import TrackParams
        >>> sc = TrackParams.from_physical(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="48e6",
        ...                                k_b="108e6", k_f="60e6")
        >>> u = sc.unit_conversions(load=98100)
        >>> u["time"][0].factor, u["force"][0].factor, [c.suffix for c in u["speed"]]
        (Fraction(1, 1000), Fraction(98100, 1), ['mps', 'kmh'])
        """
        with self._prec():
            two_pi = 2 * mpmath.pi
            out = dict(velocity_conversions(self.v_ref))
            out["time"] = (UnitConversion("s", self.time_scale),)
            out["frequency"] = (UnitConversion("Hz", self._as_mpf(self.frequency_scale) / two_pi),)
            out["rate"] = (UnitConversion("1_per_s", self.frequency_scale),)
            out["length"] = (UnitConversion("m", self.length_scale),)
            out["wavelength"] = (UnitConversion("m", two_pi * self._as_mpf(self.length_scale), True),)
            if self.inputs:
                out["mass"] = (UnitConversion("kg", self.mass_scale),)
                out["stiffness"] = (UnitConversion("N_per_m", self.stiffness_scale),)
            if load is not None:
                unit = self._load(load) / to_fraction(eta_C, "eta_C")
                w = self.deflection_scale(unit)
                out["deflection"] = (UnitConversion("mm", 1000 * w),)
                out["force"] = (UnitConversion("N", unit),)
        return out

    # ------------------------------------------------------------------ time and frequency
    def time_s(self, tau):
        """t = τ/(χ v_ref) = τ √(m/k_f) in seconds (τ = χ v_ref t, Eq. 10); arrays give float arrays."""
        return self._times(tau, self.time_scale, "tau")

    def tau_of(self, t_s):
        """τ = t χ v_ref for a time in seconds (the inverse of :meth:`time_s`)."""
        return self._times(t_s, self.frequency_scale, "t")

    def frequency_rad_s(self, q):
        """ω = q χ v_ref = q √(k_f/m) in rad/s: the time factor e^{iqτ} is e^{iωt}."""
        return self._times(q, self.frequency_scale, "q")

    def frequency_hz(self, q):
        """f = ω/2π = q √(k_f/m)/(2π) in Hz (see :meth:`frequency_rad_s`)."""
        with self._prec():
            return self._times(q, self._as_mpf(self.frequency_scale) / (2 * mpmath.pi), "q")

    def q_of_hz(self, f_hz):
        """q = 2π f/(χ v_ref) for a frequency in Hz (the inverse of :meth:`frequency_hz`)."""
        with self._prec():
            return self._times(f_hz, 2 * mpmath.pi * self._as_mpf(self.time_scale), "f")

    # ------------------------------------------------------------------ lengths
    def length_m(self, xi):
        """x − vt = ξ/χ in metres (ξ = χ(x − vt), Eq. 10)."""
        return self._times(xi, self.length_scale, "xi")

    def xi_of(self, x_m):
        """ξ = χ x for a distance in metres (the inverse of :meth:`length_m`)."""
        return self._times(x_m, self._reciprocal(self.length_scale), "x")

    def wavelength_m(self, p):
        """The wavelength 2π/(pχ) in metres of the wavenumber p (the factor e^{ipξ})."""
        with self._prec():
            return self._times(p, 2 * mpmath.pi * self._as_mpf(self.length_scale), "p", inverse=True)

    # ------------------------------------------------------------------ deflection and force
    def deflection_mm(self, w, load):
        """w = w̃ w_st in millimetres, w_st = Pχ/(2k_f), for the load ``load`` = P in N."""
        with self._prec():
            return self._times(w, 1000 * self.deflection_scale(load), "w")

    def w_of_mm(self, w_mm, load):
        """w̃ = w/w_st for a deflection in millimetres (the inverse of :meth:`deflection_mm`)."""
        with self._prec():
            return self._times(w_mm, self._reciprocal(1000 * self.deflection_scale(load)), "w_mm")

    def force_n(self, ratio, load):
        """F = η̃ P in newtons for a force ratio η̃ (ηC = P/P = 1, η̃Pc = F/P) and the load P = ``load``."""
        return self._times(ratio, self._load(load), "ratio")

    def weight_of(self, mass_kg, g=GRAVITY):
        """The weight P = M g in newtons of a mass in kg (g = 9.81 m/s², :data:`GRAVITY`)."""
        with self._prec():
            M = to_fraction(mass_kg, "mass")
        if M <= 0:
            raise ValueError(f"mass must be > 0 kg, got {_text(M)}")
        return self._times(M, to_fraction(g, "g"), "mass")

    def weight_of_eta_M(self, eta_M, g=GRAVITY):
        """The weight M g in newtons of the moving mass ηM (M = ηM m/χ, g = 9.81 m/s²)."""
        return self._times(self.mass_of_eta_M(eta_M), to_fraction(g, "g"), "mass")

    # ------------------------------------------------------------------ mass and axial force
    def eta_M_of_mass(self, mass_kg) -> mpmath.mpf:
        """ηM = M χ / m (Eq. 14) for a moving mass M in kg (m: the rail mass per length)."""
        with self._prec():
            M = to_fraction(mass_kg, "mass")
        if M <= 0:
            raise ValueError(f"mass must be > 0 kg, got {_text(M)}")
        return self._as_mpf(self._times(M, self._reciprocal(self.mass_scale), "mass"))

    def mass_of_eta_M(self, eta_M) -> mpmath.mpf:
        """M = ηM m / χ in kg."""
        with self._prec():
            return self._as_mpf(self._times(eta_M, self.mass_scale, "eta_M"))

    def axial_force_of(self, eta_N) -> mpmath.mpf:
        """N = 2 ηN √(k_f EI) in newtons (Eq. 14)."""
        with self._prec():
            e = _mpf(to_fraction(eta_N, "eta_N"))
            return 2 * e * mpmath.sqrt(self._input("k_f") * self._input("EI"))

    # ----------------------------------------------------------- vehicle parameters
    def _vehicle_input(self, x, name, unit, *, positive=True) -> mpmath.mpf:
        with self._prec():
            f = to_fraction(x, name)
        if (f <= 0) if positive else (f < 0):
            unit = f" {unit}" if unit else ""
            raise ValueError(f"{name} must be {'>' if positive else '>='} 0{unit}, got {_text(f)}")
        with self._prec():
            return _mpf(f)

    def kappa_c_of(self, k_c) -> mpmath.mpf:
        """κc = k_c χ/k_f (Eq. 104, docs/errata.md entry 10) for a contact stiffness k_c in N/m."""
        k = self._vehicle_input(k_c, "k_c", "N/m")
        with self._prec():
            return k / self._as_mpf(self.stiffness_scale)

    def k_c_of(self, kappa_c) -> mpmath.mpf:
        """k_c = κc k_f/χ in N/m (the inverse of :meth:`kappa_c_of`)."""
        k = self._vehicle_input(kappa_c, "kappa_c", "")
        with self._prec():
            return k * self._as_mpf(self.stiffness_scale)

    def kappa_s_of(self, k_s) -> mpmath.mpf:
        """κs = k_s χ/k_f for a vehicle's suspension stiffness k_s in N/m (not the ballast shear
        stiffness ``k_s`` of :meth:`TrackParams.from_physical`)."""
        k = self._vehicle_input(k_s, "k_s", "N/m")
        with self._prec():
            return k / self._as_mpf(self.stiffness_scale)

    def k_s_of(self, kappa_s) -> mpmath.mpf:
        """The suspension stiffness k_s = κs k_f/χ in N/m (the inverse of :meth:`kappa_s_of`)."""
        k = self._vehicle_input(kappa_s, "kappa_s", "")
        with self._prec():
            return k * self._as_mpf(self.stiffness_scale)

    def eta_d_of(self, c_s) -> mpmath.mpf:
        """ηd = c_s χ/(2√(m k_f)) for a suspension damper c_s in N s/m (≥ 0)."""
        c = self._vehicle_input(c_s, "c_s", "N s/m", positive=False)
        with self._prec():
            return c / (2 * mpmath.sqrt(self._input("m") * self._input("k_f")) * self._as_mpf(self.length_scale))

    def c_s_of(self, eta_d) -> mpmath.mpf:
        """The suspension damper c_s = 2 ηd √(m k_f)/χ in N s/m (the inverse of :meth:`eta_d_of`)."""
        e = self._vehicle_input(eta_d, "eta_d", "", positive=False)
        with self._prec():
            return 2 * e * mpmath.sqrt(self._input("m") * self._input("k_f")) * self._as_mpf(self.length_scale)

    def __str__(self) -> str:
        with self._prec():
            kmh = self._kmh_factor()
            return (f"v_ref = {mpmath.nstr(self.v_ref, 8)} m/s ({mpmath.nstr(kmh, 8)} km/h), "
                    f"chi = {mpmath.nstr(self.chi, 8)} 1/m for {self.params}")
