"""Time history of the moving mass with a contact spring (Sec. 4.2, Eqs. 99–117, Figs. 21, 22).

The mass and the beam are joined by a spring that can only push (Heaviside contact):
(ηM/2) z̃'' = ηC − η̃Pc, η̃Pc = (κc/2)(z̃ − w̃(0, τ)) H(z̃ − w̃(0, τ)), w̃(0, τ) = 8 ∫ g_w(τ − ς)
η̃Pc(ς) dς, g_w(τ) = (1/2π) ∫ G_w(0, 0, iq) e^{iqτ} dq, g_z(τ) = 2τ/ηM.  The spring is
compressed when the mass is *below* the beam (downward displacements positive), so it pushes
when z̃ > w̃; the "(w̃ − z̃) H(w̃ − z̃)" of Eqs. 103, 107, 117 as read has the wrong sign (with it
the static contact would be an anti-spring; docs/errata.md, entry 1).  The discretization of
the beam's convolution is :mod:`trackstab_exact.green.kernel`'s, the step recursion
:mod:`trackstab_exact.green.stepping`'s.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from trackstab_exact.core.checks import check_alpha, positive
from trackstab_exact.guards import check_params
from trackstab_exact.core.checks import check_rtol
from trackstab_exact.green.kernel import GreenKernel, green_kernel
from trackstab_exact.green.pathsampling import lagrange4
from trackstab_exact.green.stepping import ContactProblem, step_series
from trackstab_exact.errors import AccuracyWarning
from trackstab_exact.params import TrackParams, short_text
from trackstab_exact.progress import resolve as resolve_progress
from trackstab_exact.core.caches import register
from trackstab_exact.results import TableMixin, draw

__all__ = ["GreenTimeSeries", "green_time_series"]


@dataclass(frozen=True)
class GreenTimeSeries(TableMixin):
    """Result of :func:`green_time_series`: the mass–beam history with a contact spring.

    Attributes
    ----------
    tau : ndarray
        τ_n = nΔτ.
    w : ndarray
        w̃(0, τ_n) (beam under the mass).
    z : ndarray
        z̃(τ_n) (the mass).
    contact_force : ndarray
        η̃Pc(τ_n) (0 where contact is lost).
    kernel : GreenKernel
        The kernel used.
    dtau_error : float or None
        Estimated ``max |error of w̃| / max |w̃|`` from the step: ``|w̃_Δτ − w̃_2Δτ|/3`` at the
        common times (Richardson, second order); None when not checked (``check=False``), NaN
        when the run at 2Δτ diverged.
    dtau_needed : float or None
        The Δτ that brings the estimate to ``rtol`` (set when the check failed).
    rtol : float
        The requested accuracy of the check.

    Notes
    -----
    ``to_physical(scaling, load=None)`` gives the history in seconds, millimetres and newtons
    (columns ``t_s``, ``w_mm``, ``z_mm``, ``contact_force_N``), the load P defaulting to the
    weight M g of the moving mass (:meth:`trackstab_exact.results.TableMixin.to_physical`).
    """

    params: TrackParams
    alpha: Fraction
    eta_M: Fraction
    kappa_c: Fraction | None
    eta_C: Fraction
    unilateral: bool
    tau: np.ndarray = field(repr=False)
    w: np.ndarray = field(repr=False)
    z: np.ndarray = field(repr=False)
    contact_force: np.ndarray = field(repr=False)
    kernel: GreenKernel = field(repr=False)
    dtau_error: float | None = None
    dtau_needed: float | None = None
    rtol: float | None = None

    @property
    def guarantee(self) -> str:
        """A-posteriori when the Δτ check ran (``dtau_error``), else none."""
        if self.dtau_error is None:
            return "none: the Δτ check was not run (check=False); no estimate of the time-stepping error"
        return ("a-posteriori: Richardson check against the series at 2Δτ (dtau_error; dtau_needed "
                "when it exceeds rtol)")

    @property
    def table_title(self) -> str:  # type: ignore[override]
        kc = "rigid" if self.kappa_c is None else short_text(self.kappa_c)
        acc = ""
        if self.dtau_error is not None:
            acc = (f"; Δτ error ≈ {self.dtau_error:.2g}" if self.dtau_needed is None else
                   f"; Δτ error ≈ {self.dtau_error:.2g} > rtol — use Δτ ≤ {self.dtau_needed:.3g}")
        return (f"Green's-function time series (Eqs. 114–117), α = {short_text(self.alpha)}, ηM = {short_text(self.eta_M)}, "
                f"κc = {kc}, Δτ = {self.kernel.dtau:g}{acc}")

    def _n_records(self) -> int:
        return int(self.tau.size)

    def _records_at(self, idx) -> list[dict]:
        return [{"tau": float(self.tau[i]), "w": float(self.w[i]), "z": float(self.z[i]),
                 "contact_force": float(self.contact_force[i])} for i in idx]

    @property
    def contact(self) -> np.ndarray:
        """True where the spring is compressed (contact), False where it is lost."""
        return self.contact_force > 0

    @property
    def static_deflection(self) -> float:
        """4 ηC K(0, 0)/π = 8 ηC G_w(0): the steady deflection under the moving force."""
        return float(8 * float(self.eta_C) * self.kernel.G0)

    def at(self, taus) -> np.ndarray:
        """w̃(0, τ) at arbitrary τ in [0, τ_max] (cubic interpolation between the steps)."""
        t = np.asarray(taus, dtype=float)
        if np.any(t < 0) or np.any(t > self.tau[-1] * (1 + 1e-12)):
            raise ValueError(f"taus must lie in [0, {self.tau[-1]}]")
        x = np.clip(t / self.kernel.dtau, 0, self.tau.size - 1)
        b = np.clip(np.floor(x).astype(int), 1, max(1, self.tau.size - 3))
        s = x - b
        wts = lagrange4(s)
        return sum(wi * self.w[np.clip(b + j, 0, self.w.size - 1)] for wi, j in zip(wts, (-1, 0, 1, 2)))

    def growth_rate(self, tau_min=None, tau_max=None) -> float:
        """Exponential rate σ of the oscillation about the static deflection, w̃ − w_st ~ e^{στ}.

        Least-squares slope of log of the local maxima of ``|w̃ − w_st|`` in [tau_min, tau_max]
        (default: the second half of the series).  Negative: decaying (stable).
        """
        t0 = self.tau[-1] / 2 if tau_min is None else float(tau_min)
        t1 = self.tau[-1] if tau_max is None else float(tau_max)
        d = np.abs(self.w - self.static_deflection)
        m = (self.tau >= t0) & (self.tau <= t1)
        dd, tt = d[m], self.tau[m]
        pk = np.nonzero((dd[1:-1] >= dd[:-2]) & (dd[1:-1] > dd[2:]))[0] + 1
        if pk.size < 3:
            raise ValueError("growth_rate: fewer than 3 oscillation peaks in the window")
        A = np.vstack([tt[pk], np.ones(pk.size)]).T
        slope, _ = np.linalg.lstsq(A, np.log(dd[pk]), rcond=None)[0]
        return float(slope)

    def table_rows(self) -> list[dict]:
        return self._records_at(range(self.tau.size))

    def plot(self, ax=None, **kw):
        """w̃(0, τ) against τ (:func:`trackstab_exact.plotting.plot_green_series`); returns the figure."""
        kw.setdefault("every", max(1, self.tau.size // 20000))
        kw.setdefault("title", self.table_title)
        return draw("plot_green_series", [self], ax, **kw).figure


_COARSE_KERNELS: dict = {}
register("green.series: kernels at 2Δτ of the step check", _COARSE_KERNELS.clear, lambda: len(_COARSE_KERNELS))


def _coarse_kernel(params, a_ex, dt, n, weights):
    """The kernel at 2Δτ for the step check (kept for the next series with the same settings)."""
    key = (params, a_ex, dt, n, weights)
    if key not in _COARSE_KERNELS:
        if len(_COARSE_KERNELS) >= 4:
            _COARSE_KERNELS.pop(next(iter(_COARSE_KERNELS)))
        _COARSE_KERNELS[key] = green_kernel(params, a_ex, dt, n, weights=weights, with_g=False, progress=False)
    return _COARSE_KERNELS[key]


def _dtau_check(params, a_ex, dt, n, problem: ContactProblem, weights, w, rtol):
    """(error estimate, Δτ needed or None): the series again at 2Δτ, Richardson for order 2."""
    n2 = n // 2
    if n2 < 4:
        return None, None
    try:
        k2 = _coarse_kernel(params, a_ex, 2 * dt, n2, weights)
        w2 = step_series(k2.omega, 2 * dt, n2, problem)[0]
    except ValueError:
        return math.nan, dt / 2
    scale = float(np.max(np.abs(w))) or 1.0
    err = float(np.max(np.abs(w[: 2 * n2 + 1: 2] - w2))) / 3 / scale
    if err <= rtol:
        return err, None
    return err, dt * math.sqrt(rtol / err) * 0.9


def _warn_coarse_step(dt, err, need, rtol):
    what = ("the check at 2Δτ diverged" if math.isnan(err) else
            f"its estimated error is {err:.2g} of max |w| (rtol = {rtol:g})")
    first = ("" if math.isnan(err) or err < 0.05 else
             " (far from converged, so a first estimate: the check repeats at the new step)")
    warnings.warn(f"green_time_series: Δτ = {dt:g} is too coarse: {what}; use dtau ≤ {need:.3g}{first}",
                  AccuracyWarning, stacklevel=3)


def green_time_series(params, alpha, eta_M, kappa_c, tau_max, dtau, *, eta_C=1, unilateral: bool = True,
                      weights: str = "cq", kernel: GreenKernel | None = None,
                      progress=None, rtol: float = 1e-3, check: bool = True) -> GreenTimeSeries:
    """Time history of the moving mass on the beam with a contact spring (Sec. 4.2, Eqs. 99–117).

    Beam and mass start at rest, the spring unstressed; at τ = 0 the force ηC starts to act on
    the mass (homogeneous initial conditions, assumption (v)).  Unknowns at τ_n = nΔτ:

    * contact force η̃Pc,n = (κc/2)(z̃_n − w̃_n) H(z̃_n − w̃_n) (Eqs. 107, 117; the spring is
      compressed when the mass is below the beam surface, downward positive; contact can be lost
      and regained);
    * beam w̃_n = 8 Σ_j ω_{n−j} η̃Pc,j (Eqs. 108, 115; ω from :func:`green_kernel`);
    * mass (ηM/2) z̃'' = ηC − η̃Pc (Eqs. 106, 109, 116, g_z = 2τ/ηM).

    The three give η̃Pc,n from one linear equation (or 0 if the spring would be in tension).

    Parameters
    ----------
    params : TrackParams (damped);  alpha : α > 0;  eta_M : ηM > 0
    kappa_c : κc > 0, or None for a rigid (bilateral) contact — the semi-analytical model
    tau_max : final time (the last step is the first τ_n ≥ tau_max);  dtau : Δτ
    eta_C : force ratio ηC (1 in the paper)
    unilateral : the Heaviside contact (default); False keeps a linear spring (tension allowed)
    weights : "cq" (default, unconditionally stable), "exact" or "paper" — see
        :func:`green_kernel` (the latter two are unstable for stiff springs)
    kernel : a precomputed :class:`GreenKernel` (same α, Δτ, weights, enough steps) to reuse
    progress : tqdm bars (None: the session default, :mod:`trackstab_exact.progress`)
    rtol, check : the step check: the series is recomputed at 2Δτ (half the steps, about half
        the cost) and the difference gives the error of the Δτ series (Richardson, order 2);
        above ``rtol`` (relative to ``max |w̃|``) an :class:`~trackstab_exact.AccuracyWarning` names
        the Δτ needed.  The estimate is in ``dtau_error``/``dtau_needed`` of the result.

    Returns
    -------
    GreenTimeSeries with numpy arrays ``tau``, ``w``, ``z``, ``contact_force``.

    Examples
    --------
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case3").with_damping("0.01")
    >>> g = green_time_series(P, "0.4637", 60, None, 20, 0.05)     # rigid contact, 400 steps
    >>> g.w.size, g.dtau_error < 1e-3
    (401, True)
    """
    params = check_params(params)
    a_ex = check_alpha(alpha)
    eM = positive(eta_M, "eta_M")
    kc = None if kappa_c is None else positive(kappa_c, "kappa_c")
    eC = positive(eta_C, "eta_C")
    T = float(positive(tau_max, "tau_max"))
    dt = float(positive(dtau, "dtau"))
    n = int(math.ceil(T / dt - 1e-9))
    if n > 50_000_000:
        raise ValueError(f"{n} steps requested; reduce tau_max/dtau")
    if kernel is None:
        kernel = green_kernel(params, a_ex, dt, n, weights=weights, with_g=False, progress=progress)
    elif kernel.alpha != a_ex or kernel.dtau != dt or kernel.n_steps < n or kernel.weights != weights:
        raise ValueError("kernel does not match (alpha, dtau, weights) or is too short")
    problem = ContactProblem.for_weights(eM, kc, eC, unilateral, weights)
    from tqdm import tqdm
    bar = tqdm(total=n + 1, desc="Green's series", unit="step", disable=not resolve_progress(progress),
               leave=False)
    try:
        w, z, P = step_series(kernel.omega, dt, n, problem, bar)
    finally:
        bar.close()
    err = need = None
    rtol = check_rtol(rtol)
    if check:
        err, need = _dtau_check(params, a_ex, dt, n, problem, weights, w, rtol)
        if need is not None:
            _warn_coarse_step(dt, err, need, rtol)
    tau = np.arange(n + 1) * dt
    return GreenTimeSeries(params=params, alpha=a_ex, eta_M=eM, kappa_c=kc, eta_C=eC, unilateral=bool(unilateral),
                           tau=tau, w=w, z=z, contact_force=P, kernel=kernel, dtau_error=err, dtau_needed=need,
                           rtol=rtol)
