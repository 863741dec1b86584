"""Long simply supported beam on the three layers: undamped modes and moving-force response (Sec. 3.4).

The infinite-beam results are validated on a long finite beam, as the paper does (Sec. 3.4,
Eqs. 59–71).  In fixed dimensionless coordinates x̃ = χ x, τ = χ v_ref t the free, undamped
motion is (Eqs. 59–61, signs restored, row 1 divided by its mass 4)

    w'''' / 4 + ηN w'' + w_ττ + κp (w − u_s)              = 2 ηC δ(x̃ − X(τ))
    μs u_s,ττ − κp (w − u_s) + κb (u_s − u_b)              = 0
    μb u_b,ττ − κb (u_s − u_b) + u_b − ηs u_b''            = 0

with the moving force on the right (the steady-state equations of Sec. 3.3 in fixed
coordinates; X(τ) = x̃0 + α τ is the load position).  With simple supports at x̃ = 0 and
x̃ = L̃ = L χ all three fields are expanded in sin(p_n x̃), p_n = n π / L̃ (the paper's
p = n π / (L χ)).  For each n the amplitudes solve (S(p_n) − ϖ² M) φ = 0 (Eq. 67); the
determinant is the cubic of Eq. 68 (generated ``modal_cubic``).  Dividing row 1 of S and M by 4
gives the symmetric pencil (S′, M′ = diag(1, μs, μb)), so the modes are M′-orthogonal:

    φ_j^T M′ φ_k = δ_jk,    φ_j^T S′ φ_k = ϖ_k² δ_jk   (for the same n; sin(p_n x̃) are
    orthogonal across n).

Projecting the load on mode (n, k) gives, for a beam at rest at τ = 0,

    a_nk'' + ϖ_nk² a_nk = (4 ηC / L̃) φ_nk,W sin(p_n X(τ)),

whose closed-form solution is :func:`_duhamel` (no quadrature; stable at resonance
Ω = p_n α = ϖ_nk, where it grows linearly in τ).  The deflections are
w = Σ a_nk φ_nk,W sin(p_n x̃) (likewise u_s, u_b with the V, U components).

Damping is not part of this model (the paper keeps the analysis real with undamped modes):
parameters with ηp, ηb, ηf ≠ 0 are accepted only with ``ignore_damping=True``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from trackstab_exact import _generated as gen
from trackstab_exact.guards import check_params
from trackstab_exact.core.numbers import real_arg as _real_arg
from trackstab_exact.guards import BucklingError, buckling_message
from trackstab_exact.params import TrackParams
from trackstab_exact.resonance.modal import branch_squares
from trackstab_exact.results import TableMixin

__all__ = [
    "FiniteBeamModes",
    "FiniteBeamResponse",
    "finite_beam_modes",
    "finite_beam_response",
    "finite_beam_field",
]


def real_arg(x, name, **kw):
    """``core.numbers.real_arg`` also for numpy scalars (read as Python numbers)."""
    if isinstance(x, np.generic):
        x = x.item()
    return _real_arg(x, name, **kw)


# ----------------------------------------------------------------------------- modes
@dataclass(frozen=True, eq=False)
class FiniteBeamModes(TableMixin):
    """Undamped modes of the simply supported three-layer beam (Sec. 3.4, Eqs. 66–68).

    Attributes
    ----------
    params : TrackParams
        The model (damping ignored).
    length : float
        Dimensionless length L̃ = L χ.
    n : ndarray of int, shape (N,)
        Half-wave numbers 1..N.
    p : ndarray, shape (N,)
        Wave numbers p_n = n π / L̃.
    omega : ndarray, shape (N, 3)
        Natural frequencies ϖ_nk > 0, ascending in k (beam-, sleeper-, ballast-dominated order
        is not implied; k only sorts).
    shapes : ndarray, shape (N, 3, 3)
        ``shapes[n, k] = (W, V, U)``: amplitudes of w, u_s, u_b in mode (n, k), normalized so
        that φ^T M′ φ = 1 with M′ = diag(1, μs, μb), sign fixed by W ≥ 0.
    """

    params: TrackParams
    length: float
    n: np.ndarray = field(repr=False)
    p: np.ndarray = field(repr=False)
    omega: np.ndarray = field(repr=False)
    shapes: np.ndarray = field(repr=False)

    guarantee: ClassVar[str] = "none: float roots of the modal cubic at each p_n"

    table_title = "Finite-beam modes (first rows)"

    @property
    def n_modes(self) -> int:
        return int(self.omega.size)

    def orthogonality_error(self) -> tuple[float, float]:
        """Largest deviations of Φ^T M′ Φ from I and of Φ^T S′ Φ from diag(ϖ²) (relative).

        Checked per n over the three modes of that n (different n are orthogonal through the
        sines).  Returns ``(mass_error, stiffness_error)``.

        Examples
        --------
        >>> from trackstab_exact import TrackParams
        >>> m = finite_beam_modes(TrackParams.preset("case4"), 20, n_modes=8)
        >>> max(m.orthogonality_error()) < 1e-12
        True
        """
        Pt = self.params.as_tuple(float)
        Mp = np.diag([1.0, float(self.params.mu_s), float(self.params.mu_b)])
        Sp = _symmetric_stiffness(self.p, Pt)
        Phi = np.transpose(self.shapes, (0, 2, 1))  # columns are modes
        mm = np.einsum("nik,ij,njl->nkl", Phi, Mp, Phi)
        kk = np.einsum("nik,nij,njl->nkl", Phi, Sp, Phi)
        eye = np.eye(3)[None]
        w2 = self.omega ** 2
        m_err = float(np.abs(mm - eye).max())
        scale = w2[:, :, None] * np.ones((1, 1, 3))
        k_err = float((np.abs(kk - w2[:, :, None] * eye) / np.maximum(scale, 1e-300)).max())
        return m_err, k_err

    def table_rows(self) -> list[dict]:
        rows = []
        for i in range(min(len(self.n), 10)):
            rows.append({"n": int(self.n[i]), "p": float(self.p[i]),
                         "omega_1": float(self.omega[i, 0]), "omega_2": float(self.omega[i, 1]),
                         "omega_3": float(self.omega[i, 2])})
        return rows


def _check_params(params, ignore_damping: bool) -> TrackParams:
    params = check_params(params, stable=False)  # buckling shows as a natural frequency ϖ² ≤ 0
    if not params.undamped:
        if not ignore_damping:
            raise ValueError(
                "params: the finite-beam model uses undamped modes (Sec. 3.4); pass "
                "params.undamped_copy() or ignore_damping=True")
        params = params.undamped_copy()
    return params


def _symmetric_stiffness(p, Pt) -> np.ndarray:
    """S′(p) = diag(1/4, 1, 1) S(p) (Eq. 67), batched over p: shape (N, 3, 3)."""
    p = np.asarray(p, dtype=float)
    Sm = gen.S(p, *Pt)
    out = np.empty(p.shape + (3, 3))
    for i in range(3):
        for j in range(3):
            out[..., i, j] = np.broadcast_to(np.asarray(Sm[i][j], dtype=float), p.shape)
    out[..., 0, :] /= 4.0
    return out


def _null_vectors(Sp, Mp, lam) -> np.ndarray:
    """Unit null vectors of the symmetric rank-2 matrices S′ − λ M′ (largest row cross product)."""
    A = Sp[:, None, :, :] - lam[:, :, None, None] * Mp[None, None]
    r0, r1, r2 = A[..., 0, :], A[..., 1, :], A[..., 2, :]
    c = np.stack([np.cross(r0, r1), np.cross(r0, r2), np.cross(r1, r2)], axis=-2)
    norms = np.linalg.norm(c, axis=-1)
    best = np.argmax(norms, axis=-1)
    v = np.take_along_axis(c, best[..., None, None], axis=-2)[..., 0, :]
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def finite_beam_modes(params: TrackParams, length, *, n_modes: int | None = None,
                      p_max=None, ignore_damping: bool = False) -> FiniteBeamModes:
    """Undamped modes of a simply supported beam of dimensionless length L̃ (Sec. 3.4).

    Parameters
    ----------
    params : TrackParams
        Model parameters; must be undamped unless ``ignore_damping``.
    length : number
        L̃ = L χ > 0.
    n_modes : int, optional
        Number of half-wave numbers n = 1..N (3 N modes).  Default from ``p_max``.
    p_max : number, optional
        Largest wave number kept, N = floor(p_max L̃ / π); default 40 (beam-mode terms decay
        like p⁻⁴, so the deflection converges fast).

    Returns
    -------
    FiniteBeamModes
        p_n = n π / L̃, ϖ_nk from the cubic det(S(p_n) − ϖ² M) = 0 (Eq. 68) and
        M′-normalized shapes (W, V, U).

    Examples
    --------
    The first eigenfrequencies of an undamped Case 4 beam of length 20 (three per wave number
    p = nπ/L, Sec. 3.4):

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> m = finite_beam_modes(P.undamped_copy(), 20, n_modes=8)
    >>> round(float(m.p[0]), 10), [round(float(w), 6) for w in m.omega[0]]
    (0.1570796327, [0.1303, 0.227173, 0.338969])
    """
    params = _check_params(params, ignore_damping)
    L = float(real_arg(length, "length", positive=True))
    if n_modes is None:
        pm = 40.0 if p_max is None else float(real_arg(p_max, "p_max", positive=True))
        n_modes = max(1, int(math.floor(pm * L / math.pi)))
    elif isinstance(n_modes, bool) or not isinstance(n_modes, (int, np.integer)) or n_modes < 1:
        raise ValueError(f"n_modes must be a positive integer, got {n_modes!r}")
    if n_modes > 2_000_000:
        raise ValueError(f"n_modes = {n_modes} is too large (reduce length or p_max)")
    Pt = params.as_tuple(float)
    n = np.arange(1, int(n_modes) + 1)
    p = n * (math.pi / L)
    lam = branch_squares(params, p)  # Eq. 68, companion + 2 Newton steps
    if np.any(lam <= 0):
        raise BucklingError(f"a natural frequency ϖ² ≤ 0 of this finite beam: {buckling_message(params)}")
    Sp = _symmetric_stiffness(p, Pt)
    Mp = np.diag([1.0, float(params.mu_s), float(params.mu_b)])
    v = _null_vectors(Sp, Mp, lam)
    mnorm = np.sqrt(np.einsum("nki,ij,nkj->nk", v, Mp, v))
    v = v / mnorm[..., None]
    sign = np.where(v[..., 0] < 0, -1.0, 1.0)
    v = v * sign[..., None]
    return FiniteBeamModes(params=params, length=L, n=n, p=p, omega=np.sqrt(lam), shapes=v)


# -------------------------------------------------------------------------- response
def _duhamel(omega, Omega, theta, tau):
    """(1/ϖ) ∫_0^τ sin(ϖ (τ − s)) sin(Ω s + θ) ds in closed form (broadcasting).

    = [ (sin(ϖτ − θ) + sin(Ωτ + θ)) / (ϖ + Ω) − τ cos(((Ω + ϖ) τ + 2θ)/2) sinc((Ω − ϖ) τ / 2) ]
      / (2 ϖ),   sinc x = sin x / x  (stable at Ω = ϖ, where the response grows ∝ τ).
    """
    x = 0.5 * (Omega - omega) * tau
    sinc = np.sinc(x / np.pi)
    first = (np.sin(omega * tau - theta) + np.sin(Omega * tau + theta)) / (omega + Omega)
    second = tau * np.cos(0.5 * (Omega + omega) * tau + theta) * sinc
    return (first - second) / (2.0 * omega)


@dataclass(frozen=True, eq=False)
class FiniteBeamResponse(TableMixin):
    """Deflections at the moving point of a simply supported beam (modal superposition).

    Attributes
    ----------
    params, alpha, length, x0 : model, velocity ratio, L̃, start position x̃0
    tau : ndarray
        Times τ (load at X(τ) = x̃0 + α τ).
    position : ndarray
        X(τ).
    w, u_s, u_b : ndarray
        Beam, sleeper and ballast deflections at x̃ = X(τ) (units of w_st, like the
        infinite-beam steady state).
    n_modes : int
        Number of modes summed (3 per half-wave number).
    """

    params: TrackParams
    alpha: float
    length: float
    x0: float
    tau: np.ndarray = field(repr=False)
    position: np.ndarray = field(repr=False)
    w: np.ndarray = field(repr=False)
    u_s: np.ndarray = field(repr=False)
    u_b: np.ndarray = field(repr=False)
    n_modes: int = 0

    guarantee: ClassVar[str] = ("none: closed-form Duhamel modal sums in float, truncated at p_max with no "
                                "truncation estimate")

    table_title = "Finite-beam response at the moving point"

    def table_rows(self) -> list[dict]:
        return [{"tau": float(t), "x": float(x), "w": float(a), "u_s": float(b), "u_b": float(c)}
                for t, x, a, b, c in zip(self.tau, self.position, self.w, self.u_s, self.u_b)]


def _prepare(params, alpha, length, x0, modes, n_modes, p_max, ignore_damping):
    a = float(real_arg(alpha, "alpha", positive=True))
    if modes is None:
        modes = finite_beam_modes(params, length, n_modes=n_modes, p_max=p_max,
                                  ignore_damping=ignore_damping)
    elif not isinstance(modes, FiniteBeamModes):
        raise ValueError("modes must be a FiniteBeamModes from finite_beam_modes()")
    L = modes.length
    if x0 is None:
        x0f = 0.1 * L
    else:
        x0f = float(real_arg(x0, "x0", nonnegative=True))
        if x0f >= L:
            raise ValueError(f"x0 must lie on the beam, 0 <= x0 < length = {L}, got {x0f}")
    return a, modes, L, x0f


def _check_tau(tau, a, L, x0):
    t = np.atleast_1d(np.asarray(tau, dtype=float))
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)):
        raise ValueError("tau must be a non-empty 1-D array of finite times")
    if np.any(t < 0):
        raise ValueError("tau must be >= 0 (the load starts at tau = 0)")
    t_exit = (L - x0) / a
    if np.any(t > t_exit * (1 + 1e-12)):
        raise ValueError(f"tau must be <= {t_exit:.6g}: the load leaves the beam at x = length")
    return t


def _amplitudes(modes, a, x0, t):
    """Modal amplitudes a_nk(τ) / (4/L̃) for the load started at rest: shape (T, N, 3)."""
    Omega = modes.p * a
    theta = modes.p * x0
    return _duhamel(modes.omega[None], Omega[None, :, None], theta[None, :, None],
                    t[:, None, None]) * modes.shapes[None, :, :, 0]


def finite_beam_response(params: TrackParams, alpha, *, length=None, tau=None, x0=None,
                         modes: FiniteBeamModes | None = None, n_modes: int | None = None,
                         p_max=None, n_tau: int = 400, ignore_damping: bool = False,
                         chunk: int = 64) -> FiniteBeamResponse:
    """Deflections under a constant force moving at α on a simply supported beam (Sec. 3.4).

    The beam is at rest when the force ηC = 1 is applied at x̃0 (away from the support, as the
    paper requires) at τ = 0; it then moves at α.  Every modal amplitude is the closed form of
    :func:`_duhamel`; the deflections at the moving point are summed over all 3 N modes.

    Parameters
    ----------
    params : TrackParams
        Undamped model (or ``ignore_damping=True``).
    alpha : number
        Velocity ratio α > 0.
    length : number
        L̃ = L χ (not needed when ``modes`` is given).
    tau : array_like, optional
        Times, 0 ≤ τ ≤ (L̃ − x̃0)/α; default ``n_tau`` points over the whole traverse.
    x0 : number, optional
        Start position, default 0.1 L̃.
    modes : FiniteBeamModes, optional
        Reuse precomputed modes (then ``length``, ``n_modes``, ``p_max`` are ignored).

    Returns
    -------
    FiniteBeamResponse

    Examples
    --------
    The deflection under a load crossing a beam of length 20 at α = 0.3 (20 instants, 8 modes):

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> r = finite_beam_response(P.undamped_copy(), "0.3", length=20, n_modes=8, n_tau=20)
    >>> r.tau.size, round(float(r.tau[-1]), 6), round(float(r.w[10]), 4)
    (20, 60.0, 24.6449)
    """
    if modes is None and length is None:
        raise ValueError("length is required (or pass modes=)")
    a, modes, L, x0f = _prepare(params, alpha, length, x0, modes, n_modes, p_max, ignore_damping)
    if tau is None:
        t = np.linspace(0.0, (L - x0f) / a, int(n_tau))
    else:
        t = _check_tau(tau, a, L, x0f)
    X = x0f + a * t
    out = np.zeros((3, t.size))
    for s in range(0, t.size, max(1, int(chunk))):
        sl = slice(s, s + chunk)
        amp = _amplitudes(modes, a, x0f, t[sl])  # (T, N, 3)
        sinX = np.sin(np.outer(X[sl], modes.p))  # (T, N)
        # field c at X: Σ_nk amp φ_c sin(p_n X)
        out[:, sl] = np.einsum("tnk,nkc,tn->ct", amp, modes.shapes, sinX)
    out *= 4.0 / L
    return FiniteBeamResponse(params=modes.params, alpha=a, length=L, x0=x0f, tau=t, position=X,
                              w=out[0], u_s=out[1], u_b=out[2], n_modes=modes.n_modes)


def finite_beam_field(params: TrackParams, alpha, tau, x, *, length=None, x0=None,
                      modes: FiniteBeamModes | None = None, n_modes: int | None = None,
                      p_max=None, ignore_damping: bool = False) -> np.ndarray:
    """Deflection shapes (w, u_s, u_b) along the beam at one time τ: array of shape (3, len(x)).

    Same model and arguments as :func:`finite_beam_response`; ``x`` are positions in [0, L̃].

    Examples
    --------
    The three layers at x = 5 and x = 10 when the load, starting at x = 2, is at x = 11
    (τ = 30, α = 0.3; rows w, u_s, u_b):

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> finite_beam_field(P.undamped_copy(), "0.3", 30, [5.0, 10.0], length=20, n_modes=8).round(4)
    array([[ 4.793 , 28.2422],
           [ 5.7164,  6.2337],
           [ 0.9264,  0.2413]])
    """
    if modes is None and length is None:
        raise ValueError("length is required (or pass modes=)")
    a, modes, L, x0f = _prepare(params, alpha, length, x0, modes, n_modes, p_max, ignore_damping)
    t = _check_tau([float(real_arg(tau, "tau", nonnegative=True))], a, L, x0f)
    xs = np.atleast_1d(np.asarray(x, dtype=float))
    if xs.ndim != 1 or not np.all(np.isfinite(xs)) or np.any(xs < 0) or np.any(xs > L):
        raise ValueError(f"x must be a 1-D array of positions in [0, {L}]")
    amp = _amplitudes(modes, a, x0f, t)[0]  # (N, 3)
    sinx = np.sin(np.outer(xs, modes.p))  # (X, N)
    return (4.0 / L) * np.einsum("nk,nkc,xn->cx", amp, modes.shapes, sinx)
