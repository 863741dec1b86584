"""The vectorized float tiers of K (float64, then longdouble): residue terms with a-posteriori
error bounds, the second basis x = p − q/α, chunked evaluation of many (α, q) points, fallback
to ball arithmetic."""

from __future__ import annotations

from fractions import Fraction
import dataclasses

import numpy as np

from trackstab_exact.core.numbers import GaussianRational

from trackstab_exact.core.polyroots import horner

from .ball import flexibility_balls
from . import point_kernel
from .error_formulas import derivative_error, derivative_residue, derivative_residue_size, pole_sensitivity, pole_shift, residue_error, residue_slope, sum_relative_error
from .float_roots import SMALL_BATCH, companion_roots, continued_roots, horner_cols, horner_d, powers, root_quality, small_powers
from .model import EPS, EPS_LD, HAVE_LD
from .stack import alpha_stack, point_stack
from .tiers import BALL, FLOAT64, LONGDOUBLE, Rung, climb
from .values import FLEXIBILITY_STATS, FlexibilityInfo


def _float_terms(C, Cabs, Nm, xi, *, radiation_dir=None, extra=None, order=None, R0=None,
                 eps=EPS, shift=None):
    """Per-root residue terms for a batch of rows of equal degree (float mode).

    C (N, n+1): den coefficients, C[:, n] != 0; Cabs (N, n+1): upper bounds of |c| plus the
    coefficient's evaluation error; Nm (N, m+1): numerator coefficients; all in the variable
    x = p − shift (``shift`` (N,) or None for x = p).  ``extra``: (Dv, Nv) coefficient arrays of
    parameter derivatives of den and num (same variable).  ``order``: a permutation along which
    neighbouring rows are close (root continuation); ``R0``: starting roots in x; ``eps``: unit
    roundoff of the float type.

    Returns a dict of (N, n) arrays: p (poles), err (error bound of p), sep, up / amb (side and
    whether it is decided), t (residue d2/d3' e^{ipξ}), terr (its error bound), g / gerr (lists,
    the derivative terms); terms are not yet restricted to the closing side.
    """
    N, m1 = C.shape
    n = m1 - 1
    if R0 is not None:
        R, err, sep, D1, D2 = root_quality(C, Cabs, R0.astype(C.dtype), eps)
    elif order is not None and N >= 48 and n >= 2:
        block = 64 if N >= 4096 else (32 if N >= 1024 else (16 if N >= 256 else 8))
        R = continued_roots(C, order, block)
        R, err, sep, D1, D2 = root_quality(C, Cabs, R, eps)
        redo = ~((sep > 50 * err).all(axis=1) & (err < 1e-8 * (np.abs(R) + 1e-300)).all(axis=1))
        if redo.any():
            ri = np.nonzero(redo)[0]
            out = root_quality(C[ri], Cabs[ri], companion_roots(C[ri]), eps)
            for arr, new in zip((R, err, sep, D1, D2), out):
                arr[ri] = new
    else:
        R, err, sep, D1, D2 = root_quality(C, Cabs, companion_roots(C), eps)
    if shift is not None:
        u = shift.astype(C.dtype)[:, None]
        p = R + u
        err = err + 2 * eps * (np.abs(u) + np.abs(p))
    else:
        p = R
    im = p.imag
    with np.errstate(all="ignore"):
        margin_k = np.abs(im) / err
    up = im > 0
    amb = ~(margin_k >= 4)
    V = small_powers(R, n)
    aV = None if V is None else np.abs(V)
    if radiation_dir is not None and amb.any():
        Deta = horner_cols(radiation_dir, R, V=V)
        with np.errstate(all="ignore"):
            v = -Deta / D1
        vdecided = np.abs(v.imag) > 1e-6 * np.abs(v)
        up = np.where(amb & vdecided, v.imag > 0, up)
        amb = amb & ~vdecided
    N0, N1 = horner_d(Nm, R, V=V)
    absR = np.abs(R).astype(float)
    nscale = horner_cols(np.abs(Nm).astype(float), absR, V=aV)
    scale = horner_cols(Cabs.astype(float), absR, V=aV)
    ex_vals = []
    for Dv, Nv in (extra or ()):
        Dp, dDv = horner_d(Dv, R, V=V)
        ex_vals.append((Dp, dDv, horner_cols(Nv, R, V=V)))
    T = residue_terms_float(p, err, sep, D1, D2, N0, N1, scale, nscale, ex_vals, xi, n, eps)
    T.update(up=up, amb=amb)
    return T


def residue_terms_float(p, err, sep, D1, D2, N0, N1, scale, nscale, ex_vals, xi, n, eps):
    """Residues d2/d3' e^{ipξ} at the poles, their parameter derivatives and error bounds (the
    formulas of the float mode, from the values of the polynomials at the poles).

    ``ex_vals``: per parameter (∂d3(p), ∂d3'(p), ∂d2(p)); the error of a derivative term is the
    size of its parts (which can cancel) times the sensitivity err·(3/sep + |d3''/d3'| + |ξ| + 1)
    to the pole position, plus their rounding."""
    with np.errstate(all="ignore"):
        r = N0 / D1
        E = np.exp(1j * xi * p) if xi != 0 else None
        t = r if E is None else r * E
        dr = residue_slope(N0, N1, D1, D2)
        dt = dr if E is None else dr * E + (1j * xi) * t
        aE = 1.0 if E is None else np.abs(E)
        terr = residue_error(dt, err, N0, D1, scale, nscale, aE, n, eps)
        gs, gerrs = [], []
        if ex_vals:
            sens = pole_sensitivity(err, sep, D1, D2, xi)
        for Dp, dDv, Np in ex_vals:
            dp = pole_shift(Dp, D1)
            g = derivative_residue(Np, N1, N0, D1, D2, dDv, dp)
            size = derivative_residue_size(Np, N1, N0, D1, D2, dDv, dp)
            if E is not None:
                g = g * E + t * (1j * xi) * dp
                size = size * aE + np.abs(t) * abs(xi) * np.abs(dp)
            gs.append(g)
            gerrs.append(derivative_error(size, sens, n, eps))
    return {"p": p, "err": err, "sep": sep, "t": t, "terr": terr, "g": gs, "gerr": gerrs, "n": n,
            "eps": eps}


def _combine_terms(T1, T2, rows):
    """Per root, the better of two evaluations (T2 covers ``rows`` of T1): the one with the
    smaller root-error bound, if both found the same root."""
    T = {k: (v.copy() if isinstance(v, np.ndarray) else ([x.copy() for x in v] if isinstance(v, list) else v))
         for k, v in T1.items()}
    p1 = T1["p"][rows]
    e1 = T1["err"][rows]
    with np.errstate(all="ignore"):
        same = np.abs(T2["p"].astype(complex) - p1) <= 10 * (e1 + T2["err"]) + 1e-12 * np.abs(p1)
    use = same & (T2["err"] < e1) & np.isfinite(T2["p"])
    for k in ("p", "err", "sep", "up", "amb", "t", "terr"):
        sub = T[k][rows]
        sub[use] = T2[k][use]
        T[k][rows] = sub
    for k in ("g", "gerr"):
        for a, b in zip(T[k], T2[k]):
            sub = a[rows]
            sub[use] = b[use]
            a[rows] = sub
    T["eps"] = max(T1["eps"], T2["eps"])
    return T


def float_sums(T, close_up):
    """Sums over the poles on the closing side and the a-posteriori relative error.

    Returns (S, rel, margin, cancel, extra_sums), margin (N, 2) = (min |Im p|/err, min sep/err);
    rel = inf where a side is undecided, a root is
    not finite, or two roots are closer than 50 times their error bound."""
    n, eps = T["n"], T["eps"]
    p, err, sep = T["p"], T["err"], T["sep"]
    bad = ~np.isfinite(p).all(axis=1) | (sep < 50 * err).any(axis=1) | T["amb"].any(axis=1)
    with np.errstate(all="ignore"):
        margin_k = np.abs(p.imag) / err
        sep_k = sep / err
    margin = np.stack([np.where(np.isfinite(margin_k), margin_k, 0).min(axis=1),
                       np.where(np.isnan(sep_k), 0, sep_k).min(axis=1)], axis=1)
    sel = T["up"] if close_up else ~T["up"]
    t = np.where(sel, T["t"], 0)
    terr = np.where(sel, T["terr"], 0)
    S = t.sum(axis=1)
    absS = np.abs(S)
    with np.errstate(all="ignore"):
        tsum = np.abs(t).sum(axis=1)
        cancel = tsum / absS
        rel = sum_relative_error(terr.sum(axis=1), tsum, S, n, eps)
    rel = np.where(np.isfinite(rel), rel, np.inf)
    rel = np.where(bad, np.inf, rel)
    extra_sums = []
    for g, gerr in zip(T["g"], T["gerr"]):
        g = np.where(sel, g, 0)
        gerr = np.where(sel, gerr, 0)
        G = g.sum(axis=1)
        with np.errstate(all="ignore"):
            grel = sum_relative_error(gerr.sum(axis=1), np.abs(g).sum(axis=1), G, n, eps)
        grel = np.where(np.isfinite(grel), grel, np.inf)
        rel = np.maximum(rel, grel)
        extra_sums.append(G)
    return S, rel, margin, cancel, extra_sums


def float_core(C, Cabs, Nm, xi, close_up, *, radiation_dir=None, extra=None, order=None, R0=None,
                eps=EPS):
    """Residue sums for a batch of rows (see :func:`_float_terms`, :func:`float_sums`).

    Returns (S, relerr, margin, cancel, extra_sums, R) where K = ±2πi S (relerr = inf: do not
    trust)."""
    T = _float_terms(C, Cabs, Nm, xi, radiation_dir=radiation_dir, extra=extra, order=order,
                     R0=R0, eps=eps)
    S, rel, margin, cancel, ex = float_sums(T, close_up)
    return S, rel, margin, cancel, ex, T["p"]


def _horner_q(B, q):
    """Rows Σ_i B[:, i] q^i for every q: (N, K) from B (K, nq) (Horner; no BLAS call, which
    with a threaded BLAS costs more than it saves at these sizes)."""
    nq = B.shape[1]
    if q.shape[0] <= SMALL_BATCH:
        dt = np.result_type(B, q)
        return powers(q.astype(dt), nq - 1) @ B.T.astype(dt)
    return horner(B[None], q[:, None])


def _float_coeffs(model, name, q, a, alpha_scalar, dtype=complex, want_abs=True, shifted=False,
                  pw=None):
    """(C, Cabs): coefficients in p (or, ``shifted``, in x = p − q/α) of ``name`` at each (q, α)
    point, and a bound of their magnitude plus evaluation error (in the float type ``dtype``:
    complex or clongdouble).  ``pw``: power tables (of q, of α) shared by the calls for a small
    batch (:func:`_point_powers`)."""
    eps = EPS if np.dtype(dtype) == np.dtype(complex) else EPS_LD
    q = q.astype(dtype)
    if alpha_scalar is not None:
        B = (model.shifted_polys_float if shifted else model.alpha_polys_float)(name, alpha_scalar, dtype)
        nq = B.shape[1]
        C = _horner_q(B, q)
        if not want_abs:
            return C, None
        Cabs = np.abs(C) + 4 * nq * eps * _horner_q(np.abs(B).astype(float), np.abs(q).astype(float))
        return C, Cabs
    A = model.dense(name, dtype)  # (K, nq, na)
    K_, nq, na = A.shape
    a = a.astype(dtype)
    if q.shape[0] <= SMALL_BATCH:
        Vq, Va = pw if pw is not None else _point_powers(model, q, a, dtype)
        Vq, Va = Vq[:, :nq], Va[:, :na]
        C = np.einsum("kij,ni,nj->nk", A, Vq, Va)
        if not want_abs:
            return C, None
        Ca = np.einsum("kij,ni,nj->nk", model.dense_abs(name, dtype), np.abs(Vq), np.abs(Va))
        return C, np.abs(C) + 4 * (nq + na) * eps * Ca
    C = _horner_q(A[:, :, na - 1], q)
    for j in range(na - 2, -1, -1):
        C *= a[:, None]
        C += _horner_q(A[:, :, j], q)
    if not want_abs:
        return C, None
    Aa = np.abs(A).astype(float)
    qa, aa = np.abs(q).astype(float), np.abs(a).astype(float)
    Ca = _horner_q(Aa[:, :, na - 1], qa)
    for j in range(na - 2, -1, -1):
        Ca *= aa[:, None]
        Ca += _horner_q(Aa[:, :, j], qa)
    Cabs = np.abs(C) + 4 * (nq + na) * eps * Ca
    return C, Cabs


def _point_powers(model, q, a, dtype):
    """Power tables of q and α (up to the largest degree of the dense tables) for a small batch."""
    nq, na = model.dense_degrees
    return powers(q.astype(dtype), nq - 1), powers(a.astype(dtype), na - 1)


#: groups of at most this many rows go through the compiled kernel; larger ones through the
#: vectorized numpy tier, which is faster per row there (bench: ~5 µs against ~8 µs a row at
#: 10^4–10^5 rows; the kernel wins below a few thousand, where numpy's per-call costs dominate)
COMPILED_ROWS_MAX = 4096


#: rows per chunk in float mode (keeps temporaries in cache)
_CHUNK = 8192


def exact_p_degree(model, af) -> int:
    """The exact degree of d3 in p at the exact α ``af`` (the table's degree when ``af`` is None):
    lower at α = 0 and where μb α² = ηs."""
    if af is None:
        return len(model.tables["d3"]) - 1
    return model.alpha_numerators("d3", af).degree()


def group_eval(model, idx, af, q_arr, alpha_arr, xif, close_up, want_q, want_a, radiation,
                dtype=complex, R0=None, rtol=1e-10, dual_basis=True):
    """Float evaluation of one group of points (equal exact p-degree of d3), in chunks.

    Returns arrays aligned with ``idx``: (S, rel, margin, cancel, extra_sums, R); rows whose
    leading coefficient vanishes in floating point get rel = inf.
    """
    eps = EPS if np.dtype(dtype) == np.dtype(complex) else EPS_LD
    M = idx.size
    qg = q_arr[idx].astype(complex)
    ag = alpha_arr[idx].astype(float)
    deg = exact_p_degree(model, af)
    nex = int(want_q) + int(want_a)
    S = np.zeros(M, dtype=complex)
    rel = np.full(M, np.inf)
    margin = np.zeros((M, 2))
    cancel = np.ones(M)
    ex_all = [np.zeros(M, dtype=complex) for _ in range(nex)]
    R_all = np.full((M, max(deg, 1)), np.nan + 0j)
    if R0 is None:
        keys = (qg.imag, qg.real) if af is not None else (qg.imag, qg.real, ag)
        order = np.lexsort(keys)
    else:
        order = np.arange(M)
    dual = dual_basis and af is not None and af != 0 and R0 is None
    for start in range(0, M, _CHUNK):
        rows = order[start:start + _CHUNK]
        qc, ac = qg[rows], ag[rows]
        pw = _point_powers(model, qc, ac, dtype) if af is None and rows.size <= SMALL_BATCH else None
        C, Cabs = _float_coeffs(model, "d3", qc, ac, af, dtype, pw=pw)
        C = C[:, :deg + 1]
        Cabs = Cabs[:, :deg + 1]
        ok = np.nonzero(C[:, deg] != 0)[0]
        if ok.size == 0:
            continue
        qo, ao = qc[ok], ac[ok]
        if pw is not None and ok.size < rows.size:
            pw = (pw[0][ok], pw[1][ok])
        Nm, extra, rdir = _side_inputs(model, qo, ao, af, dtype, deg, want_q, want_a, radiation, pw=pw)
        r = rows[ok]
        T = _float_terms(C[ok], Cabs[ok], Nm, xif, radiation_dir=rdir, extra=extra,
                         order=None if R0 is not None else np.arange(ok.size),
                         R0=None if R0 is None else R0[r], eps=eps)
        S_, rel_, m_, c_, ex_ = float_sums(T, close_up)
        if dual:
            # second basis x = p − q/α for the rows that failed (poles clustered near s = 0)
            b = np.nonzero(~(rel_ <= rtol) & np.isfinite(T["p"]).all(axis=1))[0]
            if b.size:
                FLEXIBILITY_STATS.shifted_points += int(b.size)
                u = qo[b] / float(af)
                Cs, Csa = _float_coeffs(model, "d3", qo[b], ao[b], af, dtype, shifted=True)
                Ns, exs, rds = _side_inputs(model, qo[b], ao[b], af, dtype, deg, want_q, want_a,
                                            radiation, shifted=True)
                T2 = _float_terms(Cs[:, :deg + 1], Csa[:, :deg + 1], Ns, xif, radiation_dir=rds,
                                  extra=exs, R0=T["p"][b] - u[:, None], eps=eps, shift=u)
                T = _combine_terms(T, T2, b)
                S_, rel_, m_, c_, ex_ = float_sums(T, close_up)
        S[r], rel[r], margin[r], cancel[r], R_all[r] = S_, rel_, m_, c_, T["p"]
        for a_, e_ in zip(ex_all, ex_):
            a_[r] = e_
    return S, rel, margin, cancel, ex_all, R_all


def _side_inputs(model, q, a, af, dtype, deg, want_q, want_a, radiation, shifted=False, pw=None):
    """Numerator, derivative and radiation-direction coefficient arrays for a chunk."""
    Nm, _ = _float_coeffs(model, "d2", q, a, af, dtype, want_abs=False, shifted=shifted, pw=pw)
    extra = []
    for flag, dn, nn in ((want_q, "d3_dq", "d2_dq"), (want_a, "d3_dalpha", "d2_dalpha")):
        if flag:
            Dv, _ = _float_coeffs(model, dn, q, a, af, dtype, want_abs=False, shifted=shifted, pw=pw)
            Nv, _ = _float_coeffs(model, nn, q, a, af, dtype, want_abs=False, shifted=shifted, pw=pw)
            extra.append((Dv[:, :deg + 1], Nv))
    rdir = None
    # the float path applies the radiation rule only to an undamped model; with damping an
    # undecided side goes to precision mode, which decides it from the damping itself
    if radiation and model.params.undamped:
        Deta, _ = _float_coeffs(model, "d3_deta", q, a, af, dtype, want_abs=False, shifted=shifted)
        rdir = Deta[:, :deg + 1]
    return Nm, extra, rdir


def _alpha_groups(model, alpha_arr):
    """Index groups with a common exact p-degree of d3: (indices, exact α or None)."""
    Npts = alpha_arr.size
    ua = np.unique(alpha_arr)
    if len(ua) <= 64 or len(ua) * 200 <= Npts:
        return [(np.nonzero(alpha_arr == v)[0], Fraction(float(v))) for v in ua]
    p = model.params
    crit = []
    for v in ua:
        f = Fraction(float(v))
        if f == 0 or p.mu_b * f * f == p.eta_s:
            crit.append(v)
    groups = []
    mask_crit = np.isin(alpha_arr, crit) if crit else np.zeros(Npts, bool)
    idx = np.nonzero(~mask_crit)[0]
    if idx.size:
        groups.append((idx, None))
    for v in crit:
        groups.append((np.nonzero(alpha_arr == v)[0], Fraction(float(v))))
    return groups


def flexibility_float(model, alpha_arr, q_arr, xi, derivative, radiation, rtol, fallback_digits,
                       maxprec, progress):
    """Vectorized float evaluation with automatic fallbacks; flat arrays in, flat arrays out.

    The ladder of :mod:`.tiers` on the rows of the batch: tier 1, float64 (roots continued along
    sorted q or companion eigenvalues; compiled where it applies); tier 2, for rows whose error
    estimate exceeds ``rtol``, the same in numpy longdouble (64-bit mantissa), Newton steps seeded
    by the float64 roots; tier 3, precision mode (acb) at ``fallback_digits``.
    """
    Npts = q_arr.size
    FLEXIBILITY_STATS.float_points += Npts
    batch = _Batch(model, q_arr, alpha_arr, float(xi), xi >= 0, derivative, radiation, rtol)
    out = _BatchOutputs.empty(Npts, batch.want_q, batch.want_a)
    groups = tuple(_Rows(idx, af, None) for idx, af in _alpha_groups(model, alpha_arr) if idx.size)
    rungs = [Rung(FLOAT64, lambda g: batch.float64(out, g))]
    if HAVE_LD:
        rungs.append(Rung(LONGDOUBLE, lambda g: batch.longdouble(out, g)))
    rungs.append(Rung(BALL, lambda g: batch.balls(out, g, fallback_digits, maxprec, progress)))
    climb(rungs, groups, _Rows.count)
    fb = out.tier == 3  # the rows recomputed in precision mode
    info = FlexibilityInfo(rel_error=out.rel_final, rel_error_float64=out.rel, fallback=fb,
                           min_im_margin=out.margin[:, 0], min_separation=out.margin[:, 1],
                           cancellation=out.cancel, fallback_digits=fallback_digits, tier=out.tier)
    return out.K, out.dKq, out.dKa, info


@dataclasses.dataclass(frozen=True)
class _Rows:
    """Rows of a batch waiting for a tier: their indices, their exact α (None: mixed α) and
    their float64 poles (None before tier 1)."""

    idx: np.ndarray
    af: Fraction | None
    R: np.ndarray | None

    @staticmethod
    def count(groups) -> int:
        """The number of rows in a tuple of groups."""
        return sum(int(g.idx.size) for g in groups)

    def over(self, rel, rtol) -> "_Rows":
        """The rows whose estimate ``rel`` (aligned with ``idx``) exceeds ``rtol``."""
        keep = ~(rel <= rtol)
        return _Rows(self.idx[keep], self.af, None if self.R is None else self.R[keep])


@dataclasses.dataclass(frozen=True)
class _BatchOutputs:
    """The per-point result arrays of :func:`flexibility_float`, filled in place tier by tier
    (dKq / dKa are None when that derivative is not asked for)."""

    K: np.ndarray
    dKq: np.ndarray | None
    dKa: np.ndarray | None
    rel: np.ndarray          # float64 (tier 1) estimate
    rel_final: np.ndarray    # estimate of the returned value
    margin: np.ndarray       # (N, 2): min side margin, min separation
    cancel: np.ndarray
    tier: np.ndarray

    @classmethod
    def empty(cls, n: int, want_q: bool, want_a: bool) -> "_BatchOutputs":
        """Arrays for ``n`` points before any tier has run."""
        return cls(np.zeros(n, dtype=complex), np.zeros(n, dtype=complex) if want_q else None,
                   np.zeros(n, dtype=complex) if want_a else None, np.full(n, np.inf),
                   np.full(n, np.inf), np.zeros((n, 2)), np.ones(n), np.zeros(n, dtype=np.int8))

    def store(self, gi, S, rel, ex, sgn):
        """Values (2πi-signed residue sums) and their estimate at the points ``gi``."""
        self.K[gi] = sgn * S
        j = 0
        if self.dKq is not None:
            self.dKq[gi] = sgn * ex[j]
            j += 1
        if self.dKa is not None:
            self.dKa[gi] = sgn * ex[j]
        self.rel_final[gi] = rel

    def store_tier1(self, gi, S, rel, ex, sgn, margin, cancel):
        """A float64 evaluation at ``gi``: the values and estimate, the margins, the cancellation."""
        self.store(gi, S, rel, ex, sgn)
        self.rel[gi] = rel
        self.margin[gi] = margin
        self.cancel[gi] = cancel
        self.tier[gi] = 1


@dataclasses.dataclass(frozen=True)
class _Batch:
    """The inputs of one :func:`flexibility_float` call shared by its α-groups."""

    model: object
    q: np.ndarray
    alpha: np.ndarray
    xi: float
    close_up: bool
    derivative: object       # False, True or "both"
    radiation: bool
    rtol: float

    @property
    def sign(self) -> complex:
        """K = sign · (residue sum): 2πi closing in the upper half p-plane, −2πi in the lower."""
        return (2j * np.pi) if self.close_up else (-2j * np.pi)

    @property
    def want_q(self) -> bool:
        """Whether ∂K/∂q is asked for."""
        return self.derivative in (True, "both")

    @property
    def want_a(self) -> bool:
        """Whether ∂K/∂α is asked for."""
        return self.derivative == "both"

    def eval(self, idx, af, dtype=complex, R0=None):
        """:func:`group_eval` on the points ``idx`` (exact α ``af`` or None)."""
        return group_eval(self.model, idx, af, self.q, self.alpha, self.xi, self.close_up,
                          self.want_q, self.want_a, self.radiation, dtype=dtype, R0=R0,
                          rtol=self.rtol)

    def compiled_rows(self, out: _BatchOutputs, idx, af):
        """Tier 1 at one exact α (ξ = 0, damped, full p-degree) through the compiled kernel
        (:func:`~trackstab_exact.equivalent_flexibility.point_kernel.rows_float64`, both bases):
        its rows are stored as the numpy float64 tier stores them.  Returns (the rows it could
        not evaluate, the evaluated ones, their poles)."""
        none = np.zeros(0, dtype=int)
        if not (point_kernel.AVAILABLE and af is not None and af != 0 and self.xi == 0
                and idx.size <= COMPILED_ROWS_MAX and not self.model.params.undamped):
            return idx, none, None
        st = point_stack(self.model)
        if exact_p_degree(self.model, af) != st.n:
            return idx, none, None
        qg = self.q[idx].astype(complex)
        order = np.lexsort((qg.imag, qg.real))
        qs = qg[order]
        nsum = 1 + int(self.want_q) + int(self.want_a)
        rv = point_kernel.rows_float64(st, alpha_stack(self.model, af, False, nsum),
                                       lambda: alpha_stack(self.model, af, True, nsum), qs,
                                       qs / float(af), EPS, self.close_up, self.rtol,
                                       companion_roots, nsum)
        ev = rv.evaluated
        gi = idx[order[ev]]
        out.store_tier1(gi, rv.acc[ev, 0], rv.rel[ev], [rv.acc[ev, 1], rv.acc[ev, 2]], self.sign,
                        rv.diag[ev, :2], rv.diag[ev, 2])
        FLEXIBILITY_STATS.compiled_points += int(gi.size)
        FLEXIBILITY_STATS.shifted_points += rv.shifted
        return np.sort(idx[order[~ev]]), gi, rv.R[ev]

    def float64(self, out: _BatchOutputs, groups) -> tuple:
        """Tier 1 on every group (compiled where it applies, numpy for the rest); returns the
        rows over rtol with their poles."""
        left = []
        for g in groups:
            rest, done, Rd = self.compiled_rows(out, g.idx, g.af)
            if done.size:
                left.append(_Rows(done, g.af, Rd).over(out.rel[done], self.rtol))
            if rest.size:
                S, r_, m_, c_, ex, R = self.eval(rest, g.af)
                out.store_tier1(rest, S, r_, ex, self.sign, m_, c_)
                left.append(_Rows(rest, g.af, R).over(r_, self.rtol))
        return tuple(g for g in left if g.idx.size)

    def longdouble(self, out: _BatchOutputs, groups) -> tuple:
        """Tier 2 (longdouble, seeded by the float64 poles) on the rows with finite poles;
        returns the rows still over rtol."""
        left = []
        for g in groups:
            fin = np.isfinite(g.R).all(axis=1)
            left.append(_Rows(g.idx[~fin], g.af, g.R[~fin]))
            if not fin.any():
                continue
            sub, R = g.idx[fin], g.R[fin]
            S2, r2, _m2, _c2, ex2, _R2 = self.eval(sub, g.af, dtype=np.clongdouble, R0=R)
            good = r2 <= self.rtol
            out.store(sub[good], S2[good], r2[good], [e[good] for e in ex2], self.sign)
            out.tier[sub[good]] = 2
            FLEXIBILITY_STATS.longdouble_points += int(sub.size)
            left.append(_Rows(sub[~good], g.af, R[~good]))
        return tuple(g for g in left if g.idx.size)

    def balls(self, out: _BatchOutputs, groups, digits, maxprec, progress) -> tuple:
        """Tier 3 on every row left, in index order (a tqdm bar with ``progress``); answers all."""
        it = np.sort(np.concatenate([g.idx for g in groups]))
        FLEXIBILITY_STATS.fallback_points += int(it.size)
        if progress:
            from tqdm import tqdm
            it = tqdm(it, desc="flexibility fallback", leave=False)
        for i in it:
            self.ball_fallback(out, i, digits, maxprec)
        return ()

    def ball_fallback(self, out: _BatchOutputs, i, digits, maxprec):
        """Tier 3 at point ``i``: ball arithmetic at ``digits`` digits, midpoints stored in ``out``."""
        af = Fraction(float(self.alpha[i]))
        qc = complex(self.q[i])
        qg = GaussianRational(Fraction(qc.real), Fraction(qc.imag))
        res = flexibility_balls(self.model, af, qg, Fraction(self.xi), digits, self.derivative,
                                self.radiation, maxprec)
        if isinstance(res, tuple):
            out.K[i] = complex(res[0].mid())
            if self.want_q:
                out.dKq[i] = complex(res[1].mid())
            if self.want_a:
                out.dKa[i] = complex(res[2].mid())
        else:
            out.K[i] = complex(res.mid())
        out.tier[i] = 3
        out.rel_final[i] = 10.0 ** -digits
