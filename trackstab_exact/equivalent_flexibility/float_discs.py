"""Newton inclusion discs of the poles in float64 with every rounding bounded, for many points at
once (:func:`pole_seeds`: the seeds and discs of the points of one call): the first step of the
proof in :func:`~trackstab_exact.equivalent_flexibility.ball.roots_and_sides`.

For a polynomial f of exact degree n and any point z, some root lies within n |f(z)/f'(z)| of z
(f'/f(z) = Σ_k 1/(z − p_k)); n pairwise disjoint such discs hold one root each.  Here f is d3 in
p at an exact (α, q), z a float approximation of a root, and |f(z)|, |f'(z)| are bounded above
and below in floating point, with the errors of every step bounded:

* the coefficients C_j = Σ_i B_ji q_f^i (B the correctly rounded q-polynomials at α, q_f the
  rounded q): |c_j − C_j| ≤ δ_j = 32 (n_q + 1) u Σ_i |B_ji| |q_f|^i (u = 2⁻⁵³; from the rounding
  of B and of q, |q^i − q_f^i| ≤ i u |q_f|^i (1 + 2u)^i, and Horner's γ-bound in q, each well
  under half of it);
* Horner in complex float: |f̂ − Σ C_j z^j| ≤ γ Σ |C_j| |z|^j with γ = 16 (n + 1) u (a complex
  multiply-add errs by less than 4u; the bound allows 4 times that), the same for f' from the
  coefficients j C_j;
* the bounds themselves are sums of non-negative terms, evaluated with relative errors below
  2 (n + 1) u and inflated by 1 + 2γ (or deflated by 1 − 2γ) to cover them.

Inputs with a number of float magnitude outside [1e-280, 1e280] (a coefficient, q, a sum of
magnitudes: where rounding is not relative) are not bounded here (radius inf): the ball
path takes them.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from trackstab_exact.core.polyroots import continued_roots, derivative_coeffs, horner

#: the unit roundoff of float64
U = 2.0 ** -53
#: the magnitudes (of coefficients, points and sums) the bounds are valid for
_TINY, _HUGE = 1e-280, 1e280


def coefficient_rows(B, qf):
    """Float coefficients of Σ_i B[k, i] q^i at the points ``qf`` and their error bounds.

    Parameters
    ----------
    B : ndarray (K, n_q + 1)
        Correctly rounded q-polynomial coefficients (one row per power of p).
    qf : ndarray (N,)
        The points q rounded to complex float (each part correctly rounded).

    Returns
    -------
    C : ndarray (N, K) complex
    delta : ndarray (N, K)
        |c_k(q) − C[:, k]| ≤ delta for the exact q that ``qf`` rounds and the exact coefficients
        that B rounds; inf where the magnitudes leave the bounded range.
    """
    nq = B.shape[1] - 1
    with np.errstate(all="ignore"):
        C = horner(B[None], qf[:, None])
        H = horner(np.abs(B)[None], np.abs(qf)[:, None])
    delta = 32.0 * (nq + 1) * U * H
    aB = np.abs(B)
    bad = bool(np.any((aB != 0) & ((aB < _TINY) | (aB > _HUGE))))
    if bad:
        delta[:] = np.inf
    aq = np.abs(qf)
    outside = ((aq != 0) & ((aq < _TINY) | (aq > _HUGE))) | ~(H < _HUGE).all(axis=1)
    outside |= ((H != 0) & (H < _TINY)).any(axis=1) | ~np.isfinite(C).all(axis=1)
    delta[outside] = np.inf
    return C, delta


@dataclasses.dataclass(frozen=True)
class FloatDiscs:
    """The float Newton discs of :func:`newton_disc_radii` at points Z (N, n): radii ``r`` (inf
    where not proved), lower bounds ``d_low`` of |f'(Z)| of the exact polynomial (0 where
    none), and the float values ``d`` of f'(Z) (approximations)."""

    r: np.ndarray
    d_low: np.ndarray
    d: np.ndarray


def newton_disc_radii(C, delta, Z) -> FloatDiscs:
    """Radii r (N, n) such that the exact polynomial (coefficients within ``delta`` of the rows
    of ``C``, exact degree n) has a root within r of each point of ``Z`` (N, n); inf where the
    derivative is not bounded away from 0 or the magnitudes leave the bounded range.  Also the
    bounds |f'(Z)| ≥ d_low they rest on (:class:`FloatDiscs`)."""
    n = C.shape[1] - 1
    gamma = 16.0 * (n + 1) * U
    x = np.abs(Z)
    C1 = derivative_coeffs(C)
    d1 = derivative_coeffs(delta)
    with np.errstate(all="ignore"):
        f = np.abs(horner(C, Z))
        dv = horner(C1, Z)
        S0 = horner(np.abs(C), x)
        S1 = horner(np.abs(C1), x)
        D0 = horner(delta, x)
        D1 = horner(d1, x)
        f_up = (f + gamma * S0 + D0) * (1 + 2 * gamma)
        g_err = (gamma * S1 + D1) * (1 + 2 * gamma)
        g_lo = (np.abs(dv) * (1 - 4 * U) - g_err) * (1 - 4 * U)
        r = n * f_up / g_lo * (1 + 2 * gamma)
    ok = (g_lo >= _TINY) & (S0 < _HUGE) & (S1 < _HUGE) & (x < _HUGE) & np.isfinite(r)
    ok &= ((C == 0) | (np.abs(C) >= _TINY)).all(axis=1)[:, None]
    return FloatDiscs(np.where(ok, r, np.inf), np.where(ok, g_lo, 0.0), dv)


def disjoint_rows(Z, r):
    """Per row: the discs |z − Z[k]| ≤ r[k] are pairwise disjoint (distances computed in float
    and shrunk by 8u, radii sums inflated by 4u) and all radii finite."""
    n = Z.shape[1]
    if n < 2:
        return np.isfinite(r).all(axis=1)
    with np.errstate(all="ignore"):
        d = np.abs(Z[:, :, None] - Z[:, None, :]) * (1 - 8 * U)
        s = (r[:, :, None] + r[:, None, :]) * (1 + 4 * U)
        far = d > s
    far[:, np.arange(n), np.arange(n)] = True
    return far.all(axis=(1, 2)) & np.isfinite(r).all(axis=1)


@dataclasses.dataclass(frozen=True)
class PoleSeeds:
    """Float approximations ``z`` of the n poles at one point and radii ``r`` of pairwise
    disjoint float Newton inclusion discs around them (proved, :func:`newton_disc_radii`), or None
    where not proved; with them the lower bounds ``d_low`` of |d3'(z)| and the float values
    ``d`` of d3'(z).  Iterates over ``z`` like a plain list of seeds."""

    z: np.ndarray
    r: np.ndarray | None = None
    d_low: np.ndarray | None = None
    d: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.z)

    def __iter__(self):
        return iter(self.z)


def valid_seeds(seeds, n: int) -> bool:
    """Whether ``seeds`` (a sequence, an array or :class:`PoleSeeds`) are n finite complex
    numbers that can start the Newton polish of the n poles."""
    if seeds is None or len(seeds) != n:
        return False
    z = seeds.z if isinstance(seeds, PoleSeeds) else np.asarray(seeds, dtype=complex)
    return bool(np.isfinite(z).all())


#: points of one α per companion-eigenvalue anchor in :func:`pole_seeds` (sorted along q)
SEED_COARSE = 4


def pole_seeds(model, alphas, qs) -> list:
    """Float approximations of the poles (the roots of d3 in p) at many exact (α, q), for the
    ``seeds`` of :func:`~trackstab_exact.equivalent_flexibility.ball.flexibility_balls`.

    Per exact α with at least two points: the float coefficients of d3 (the model's correctly
    rounded q-polynomials at α, Horner in q) at the points sorted along q, and their roots
    continued from point to point (:func:`~trackstab_exact.core.polyroots.continued_roots`:
    companion eigenvalues every :data:`SEED_COARSE` points, Newton from the nearest on the
    others, rows that do not converge or lose a root redone from their own eigenvalues), and
    the float Newton discs around them with every rounding bounded
    (:func:`newton_disc_radii`), kept where they are pairwise disjoint.
    :func:`~trackstab_exact.equivalent_flexibility.ball.roots_and_sides`
    takes the roots not summed from those discs and proves the others in ball arithmetic,
    falling back to ball discs of all roots, then to isolation.  Returns a list of
    :class:`PoleSeeds` aligned with the points (None where no batch seed is made).
    """
    out = [None] * len(qs)
    groups = {}
    for i, a in enumerate(alphas):
        groups.setdefault(a, []).append(i)
    for a, idx in groups.items():
        if len(idx) > 1:
            try:
                seeds = _group_seeds(model, a, [qs[i] for i in idx])
            except (OverflowError, ValueError, ZeroDivisionError):  # a float outside its range
                continue
            for i, sd in zip(idx, seeds):
                out[i] = sd
    return out


def _group_seeds(model, a, qs) -> list:
    """:func:`pole_seeds` at one exact α (list aligned with ``qs``; empty if d3 is constant)."""
    deg = model.alpha_numerators("d3", a).degree()
    if deg < 1:
        return []
    qf = np.array([complex(float(q.re), float(q.im)) for q in qs])
    order = np.lexsort((qf.imag, qf.real))
    C, delta = coefficient_rows(model.alpha_polys_float("d3", a)[:deg + 1], qf[order])
    with np.errstate(all="ignore"):
        R, _ = continued_roots(C, SEED_COARSE)
    fd = newton_disc_radii(C, delta, R)
    proved = disjoint_rows(R, fd.r)
    out = [None] * len(qs)
    for k, (j, ok) in enumerate(zip(order, proved)):
        out[j] = PoleSeeds(R[k], fd.r[k], fd.d_low[k], fd.d[k]) if ok else PoleSeeds(R[k])
    return out
