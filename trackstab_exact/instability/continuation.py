"""Continuation of a branch of Im Q = 0 in (α, q) (Q = K for a rigid mass; instability/problem.py):
branch-point tracking, adapted coordinates, predictor/corrector with error-bounded values of K
that escalate to balls."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
import math

import numpy as np

from trackstab_exact.equivalent_flexibility import PoleOnRealAxisError

from .asymptotes import TraceExits
from .restarts import TraceRestarts
from .bp_tracking import BranchPointTrack, nearest_reference, reference_point
from .problem import RIGID
from .settings import MATCH_RTOL, TRACE_RTOL, DEESCALATE_AFTER, ESCALATION, STEP_OK, S_ALPHA


@dataclass(frozen=True)
class TracePoint:
    """A point of the trace in the adapted coordinates (A = α/S_ALPHA, v) with its values:
    q, K, ∂K/∂q, ∂K/∂α, G = Im K/|K| and its derivatives, the reference branch point ``ref`` of
    the coordinates, and the noise levels of G (``tol_v`` solving for v, ``tol_A`` for A)."""

    A: float
    v: float
    af: float
    q: float
    K: complex
    Kq: complex
    Ka: complex
    G: float
    GA: float
    Gv: float
    ref: tuple
    tol_v: float
    tol_A: float
    tol: float


@dataclass
class _Walk:
    """The changing state of one trace (:meth:`Tracer.run`): the last point, the unit tangent
    in (λA, v), the metric scale λ, the step length, the samples so far, the restarts at the
    smallest step and the steps accepted at the current accuracy of K."""

    e: TracePoint
    t: tuple
    lam: float
    h: float
    samples: list
    restarts: int = 0
    accepted: int = 0
    orient: int = 0  # sign(Δα)·sign(Im ∂Q/∂q), the same at every step (0 until a step shows it)




@dataclass
class TraceSample:
    alpha: float
    q: float
    eta_M: float
    sign: int
    K: complex
    bracket: tuple = None  # a window-edge point: the traced samples (inside, outside) around it
    q_tol: float = math.nan  # an interpolated slice crossing: how far from q the root may lie


def _ref_at(ref, af):
    """(q_b, dq_b/dα) of a reference ``ref`` = (id, q_b0, q_b0', α0, q_b0'') at α: the
    quadratic model q_b0 + q_b0'Δ + q_b0''Δ²/2 (Δ = α − α0).  At branch offsets ~1e-8 (damping
    1e-10) a linear model would bend the branch artificially in (α, v)."""
    _bid, qb0, dqb0, a0, d2 = ref
    d = af - a0
    return qb0 + d * (dqb0 + 0.5 * d * d2), dqb0 + d * d2


def _converged(G, tol, d, d_prev, d_ok) -> bool:
    """Newton on G = Im K/|K| has converged: |G| is below its noise level ``tol`` and the next
    step ``d`` is either below ``d_ok`` or not shrinking (it stagnates at the rounding
    level of K: as close as the arithmetic gets).  A small |G| alone is not enough: next to
    q = 0 at a CV, G changes by 1e-11 over a step of 1e-4 in v."""
    return abs(G) < tol and (abs(d) <= d_ok or abs(d) > 0.5 * d_prev)


class Tracer(TraceExits, TraceRestarts):
    """Pseudo-arclength continuation of g(α, q) = Im K(0, q; α)/q = 0 in (A = α/S_α, v)."""

    H_MAX = 2.0
    H_MIN = 1e-12
    MAX_STEPS = 3000

    def __init__(self, params, alpha_lo, alpha_hi, eta_cap, rtol=None, problem=RIGID):
        self.params = params
        self.problem = problem  # what is traced (Im K = 0, or Im Q = 0) and the levels of its points
        self.ev_problem = problem.scan_problem  # what evaluates it
        self.shift = problem.shift  # the contact compliance c where it is not inside Q
        # the vehicle's poles near the positive real axis: fixed references (ids −2, −3, …)
        self.poles = [complex(z) for z in problem.poles() if z.real > 0 and z.imag > 0]
        self.lo, self.hi = float(alpha_lo), float(alpha_hi)
        self.eta_cap = float(eta_cap)
        self.rtol = TRACE_RTOL if rtol is None else rtol
        self.min_tier = 1
        self.track = BranchPointTrack(params)
        self.n_eval = 0
        self.tiers = [0, 0, 0, 0]
        self.rejects = {}
        self.last_err = 0.0
        self._seeds = None
        self.level = 0
        self.escalations = [0] * len(ESCALATION)
        self.q_cap = math.inf

    def _reject(self, why):
        self.rejects[why] = self.rejects.get(why, 0) + 1

    def K3(self, af, q, rtol=None):
        """Q, ∂Q/∂q, ∂Q/∂α at (α, q) (Q = K for a rigid mass) from :func:`flexibility_point`
        (seeded with the poles of the previous evaluation); the relative error bound is kept in
        ``last_err``.

        Examples
        --------
        The values a trace steps on (here K(0, 1; 0.5) of Case 4 at damping 0.01, as
        :func:`~trackstab_exact.flexibility` gives it):

        >>> from trackstab_exact import TrackParams
        >>> P = TrackParams.preset("case4").with_damping("1e-2")
        >>> tr = Tracer(P, 0.4, 0.6, 100)
        >>> K, Kq, Ka = tr.K3(0.5, 1.0)
        >>> f"{K:.6g}", tr.n_eval
        ('-0.434173-0.678675j', 1)
        """
        self.n_eval += 1
        v = self.ev_problem.point(self.params, af, q, rtol=min(rtol or 1.0, self.rtol), seeds=self._seeds,
                                  min_tier=self.min_tier)
        self._seeds = v.poles
        self.tiers[v.tier] += 1
        self.last_err = v.rel_error
        return v.K, v.Kq, v.Ka

    def ev(self, A, v, ref, rtol=None):
        """Values at (A, v).  Inside a step the reference branch point moves on the quadratic
        model of :func:`_ref_at`, so the map (A, v) → q is smooth and exactly known.  ``tol`` is
        the noise level of G = Im K/|K| (from the error bound of K at ``rtol``)."""
        af = A * S_ALPHA
        qb, dqb = _ref_at(ref, af)
        w = abs(qb.imag)
        if not (w > 0 and abs(v) < 700):  # (|v| ≥ 700: q overflows, a diverging Newton step)
            return None
        q = qb.real + w * math.sinh(v)
        if not (0 < q <= self.q_cap and math.isfinite(q)):
            return None  # (a diverging Newton step: beyond the tail every scan proved crossing-free)
        try:
            K, Kq, Ka = self.K3(af, q, rtol)
        except (PoleOnRealAxisError, ValueError):
            return None  # K undecidable here within the precision cap: not a point of the trace
        g = K.imag / q
        gq = (q * Kq.imag - K.imag) / (q * q)
        ga = Ka.imag / q
        scale = abs(K) / q
        if not (scale > 0 and math.isfinite(scale)):
            return None
        dq_dv = w * math.cosh(v)
        dw = math.copysign(1.0, qb.imag) * dqb.imag
        dq_dA = S_ALPHA * (dqb.real + dw * math.sinh(v))
        G = g / scale
        GA = (ga * S_ALPHA + gq * dq_dA) / scale
        Gv = gq * dq_dv / scale
        # noise level of G: the error bound of K, plus what the float coordinates resolve (next
        # to a core at damping 1e-10, K changes by ~1e-6 per ulp of α): "tol_v" when v is solved
        # for at fixed α, "tol_A" when α is; q is rounded in both (fq, one ulp of q: ~5e-8 there)
        noise = max(1e-10, 4 * self.last_err)
        fv = abs(Gv) * max(math.ulp(v), math.ulp(q) / dq_dv)
        fq = abs(Gv) * math.ulp(q) / dq_dv
        fa = abs(GA) * max(math.ulp(A), math.ulp(af) / S_ALPHA)
        return TracePoint(A, v, af, q, K, Kq, Ka, G, GA, Gv, ref, tol_v=noise + 2 * fv,
                          tol_A=noise + 2 * (fa + fq), tol=noise + fv + fa)

    @staticmethod
    def coords(q, ref, af=None):
        qb = ref[1] if af is None else _ref_at(ref, af)[0]
        return math.asinh((q - qb.real) / abs(qb.imag))

    def nearest(self, af, q):
        """(id, q_b, dq_b/dα) of the reference nearest to q (:func:`nearest_reference`)."""
        return nearest_reference(self.track, self.poles, af, q)

    def ref_point(self, af, bid):
        """(q_b, dq_b/dα) of reference ``bid`` at α (:func:`reference_point`)."""
        return reference_point(self.track, self.poles, af, bid)

    def make_ref(self, af, q):
        bid, qb, dqb = self.nearest(af, q)
        return (bid, qb, dqb, af, self.second_derivative(bid, af, dqb))

    def second_derivative(self, bid, af, dqb):
        """q_b'' at α by a central difference of the tracked q_b' (0 for the virtual origin)."""
        if bid < 0:
            return 0j
        h = 1e-6 * max(af, 1e-3)
        saved = (self.track.alpha, self.track.p, self.track.q, self.track.dq, self.track.ids,
                 self.track.im0)
        r1 = self.track.get(af + h, bid)
        r0 = self.track.get(af - h, bid)
        (self.track.alpha, self.track.p, self.track.q, self.track.dq, self.track.ids,
         self.track.im0) = saved
        if r0 is None or r1 is None:
            return 0j
        return (r1[1] - r0[1]) / (2 * h)

    def sample(self, e) -> TraceSample:
        K = e.K
        eta = self.problem.level_of(e.q, K.real)
        return TraceSample(e.af, e.q, eta, int(np.sign(e.Kq.imag)), K)

    def correct_fixed_alpha(self, A, v0, ref, iters=14, rtol=None):
        """Newton in v at fixed A (used at seeds, slice crossings and window edges); converged
        as :func:`_converged` says, or when the step is below 1e-11 and |G| at the new point is
        within 10× the noise level."""
        v = v0
        d_prev = math.inf
        for _ in range(iters):
            e = self.ev(A, v, ref, rtol)
            if e is None or e.Gv == 0:
                return None
            dv = -e.G / e.Gv
            if not math.isfinite(dv):
                return None
            if _converged(e.G, e.tol_v, dv, d_prev, STEP_OK * max(1.0, abs(v))):
                return e
            d_prev = abs(dv)
            v += dv
            if abs(dv) < 1e-11 * max(1.0, abs(v)):
                e = self.ev(A, v, ref, rtol)
                return e if (e is not None and abs(e.G) < 10 * e.tol_v) else None
        return None

    def corrector(self, xp, t, ref, lam=1.0, max_it=8):
        """Local-parametrization corrector: Newton in v at the predicted A when the tangent is
        not steep in (A, v) (one α per step: K's per-α tables are reused), else Newton in A at
        the predicted v (folds in α are passed this way).  Converged as :func:`_converged` says
        (noise level: the error bound of K plus the resolution of the float coordinate solved
        for), or when the step is below 1e-10 and |G| at the new point is within 10× that level."""
        A, v = xp
        fix_A = abs(lam * t[0]) >= 0.3
        d_prev = math.inf
        for it in range(1, max_it + 1):
            e = self.ev(A, v, ref)
            if e is None:
                return None, it
            der = e.Gv if fix_A else e.GA
            if der == 0 or not math.isfinite(der):
                return None, it
            d = -e.G / der
            if not math.isfinite(d) or abs(d) * (1.0 if fix_A else lam) > 2.0:
                return None, it
            small = abs(d) < 1e-10 * (max(1.0, abs(v)) if fix_A else 1.0 / lam)
            tol = e.tol_v if fix_A else e.tol_A
            d_ok = STEP_OK * (max(1.0, abs(v)) if fix_A else 1.0 / lam)
            if _converged(e.G, tol, d, d_prev, d_ok):
                return e, it
            d_prev = abs(d)
            if fix_A:
                v += d
            else:
                A += d
            if small:
                e = self.ev(A, v, ref)
                if e is None or not abs(e.G) < 10 * (e.tol_v if fix_A else e.tol_A):
                    return None, it
                return e, it
        return None, max_it

    @staticmethod
    def tangent(e, lam, t_old=None):
        """Unit tangent in the scaled coordinates (λA, v), as an unscaled direction (dA, dv)
        normalised so that hypot(λ dA, dv) = 1, oriented along ``t_old``."""
        tA, tv = -e.Gv / lam, e.GA / lam ** 2 * lam  # ∝ (−G_v, G_{A'}) with A' = λA
        # (λ dA, dv) ∝ (−G_v, G_A/λ)  ⇒  dA ∝ −G_v/λ, dv ∝ G_A/λ
        tA, tv = -e.Gv / lam, e.GA / lam
        n = math.hypot(lam * tA, tv)
        if n == 0 or not math.isfinite(n):
            return None
        tA, tv = tA / n, tv / n
        if t_old is not None and lam * lam * tA * t_old[0] + tv * t_old[1] < 0:
            tA, tv = -tA, -tv
        return (tA, tv)

    def transform_tangent(self, e, t, new_ref, lam=1.0):
        """v and the tangent direction of point ``e`` in the coordinates of ``new_ref``."""
        qb, dqb = _ref_at(e.ref, e.af)
        w = abs(qb.imag)
        v = e.v
        dw = math.copysign(1.0, qb.imag) * dqb.imag
        dq = t[0] * S_ALPHA * (dqb.real + dw * math.sinh(v)) + t[1] * w * math.cosh(v)
        dA = t[0]
        qn, dqn = _ref_at(new_ref, e.af)
        wn = abs(qn.imag)
        vn = math.asinh((e.q - qn.real) / wn)
        dwn = math.copysign(1.0, qn.imag) * dqn.imag
        dqdA = S_ALPHA * (dqn.real + dwn * math.sinh(vn))
        dv = (dq - dqdA * dA) / (wn * math.cosh(vn))
        n = math.hypot(lam * dA, dv)
        return vn, (dA / n, dv / n)

    #: the largest share of its distance to the point that another branch point (or a pole of the
    #: vehicle) may close in on it during one step, to first order
    APPROACH = 0.5

    def approach_cap(self, e, t) -> float:
        """The longest step from ``e`` along ``t`` in which no branch point of K but the reference
        (nor a pole of the vehicle) closes in on the traced point by more than :attr:`APPROACH`
        of its distance, to first order.  The metric (λA, v) keeps the curve round relative to the
        reference; a branch point that moves across the curve within a step (two singular
        frequencies about to cross) can hide a fold between the step's ends."""
        da, dq = self._phys_dir(e, t, per_step=True)  # Δα and Δq of the traced point a unit step
        self.track.at(e.af)
        others = [(z, dz) for bid, z, dz in zip(self.track.ids, self.track.q, self.track.dq)
                  if int(bid) != e.ref[0]]
        others += [(z, 0j) for k, z in enumerate(self.poles) if -2 - k != e.ref[0]]
        cap = math.inf
        for z, dz in others:
            rate = abs(da * dz - dq)
            if rate > 0:
                cap = min(cap, self.APPROACH * abs(e.q - z) / rate)
        return cap

    def _phys_dir(self, e, t, per_step=False):
        """Direction (dα/ρ, dq/ρ) in the (α, q) plane of tangent t at point e (ρ: the local
        q-scale), for comparing directions across coordinate changes; (dα, dq) a unit step
        along t with ``per_step``."""
        qb, dqb = _ref_at(e.ref, e.af)
        w = abs(qb.imag)
        dw = math.copysign(1.0, qb.imag) * dqb.imag
        da = t[0] * S_ALPHA
        dq = da * (dqb.real + dw * math.sinh(e.v)) + t[1] * w * math.cosh(e.v)
        if per_step:
            return da, dq
        rho = max(abs(e.q - qb), 1e-300)
        return (da / rho, dq / rho)

    def metric_scale(self, e):
        """λ for the metric (λA, v): the α-scale on which other branch points move past the point,
        relative to the reference, λ = S_α max_j |q_bj' − q_ref'| / |q − q_bj| (≥ 1).  Where two
        singular curves cross, K has features ~1e-6 wide in α and λ ~ 1e4 keeps them round."""
        self.track.at(e.af)
        bid = e.ref[0]
        dqb = _ref_at(e.ref, e.af)[1]
        lam = 1.0
        for k in range(self.track.q.size):
            if int(self.track.ids[k]) == bid:
                continue
            d = abs(e.q - self.track.q[k])
            if d > 0:
                lam = max(lam, S_ALPHA * abs(self.track.dq[k] - dqb) / d)
        return min(lam, 1e14)

    def _set_level(self, level) -> bool:
        """Accuracy level of K for the trace (index into :data:`ESCALATION`); False if none."""
        if level >= len(ESCALATION):
            return False
        self.level = level
        self.rtol, self.min_tier = ESCALATION[level]
        self.escalations[level] += 1
        return True

    def run(self, seed_alpha, seed_q, direction, slices, on_cross):
        """Trace from a seed point; ``direction`` ±1 orients the first tangent (+1: towards
        increasing α, or increasing v at a vertical tangent).  ``on_cross(j, sample, n)`` is
        called at every crossing of slice j (n: samples so far); it returns True when the crossing
        is the seed itself (closed), "join" when it is a point owned by another branch.
        Returns (samples, end, end_alpha).

        Where the corrector fails at the smallest step (twice, from fresh restarts) the accuracy
        of K is raised (:data:`ESCALATION`: tighter error bounds, then ball arithmetic only)
        before the trace is given up as "stalled"."""
        w = self._start(seed_alpha, seed_q, direction)
        if not isinstance(w, _Walk):
            return w
        for _ in range(self.MAX_STEPS):
            end = self._step(w, slices, on_cross)
            if end is not None:
                return end
        return w.samples, "max_steps", w.e.af

    def _start(self, seed_alpha, seed_q, direction):
        """The first point and tangent of a trace (a :class:`_Walk`), or the (samples, end, α)
        of a trace that cannot start."""
        self.track = BranchPointTrack(self.params)
        self._set_level(0)
        ref = self.make_ref(seed_alpha, seed_q)
        e = self.correct_fixed_alpha(seed_alpha / S_ALPHA, self.coords(seed_q, ref), ref)
        if e is None:
            return [], "stalled", seed_alpha
        lam = self.metric_scale(e)
        t = self.tangent(e, lam)
        if t is None:
            return [self.sample(e)], "stalled", seed_alpha
        if (t[0] if abs(lam * t[0]) > 1e-9 else t[1]) * direction < 0:
            t = (-t[0], -t[1])
        return _Walk(e, t, lam, 0.05, [self.sample(e)])

    def _step(self, w, slices, on_cross):
        """One predictor-corrector step of the walk ``w``; the (samples, end, α) of the trace
        when it ends here, else None."""
        e = w.e
        w.h = min(w.h, self.approach_cap(e, w.t))
        xp = (e.A + w.h * w.t[0], e.v + w.h * w.t[1])
        en, its = self.corrector(xp, w.t, e.ref, w.lam)
        if en is not None and not self.problem.inside(en.q, en.K.real):
            # past a zero of Re K + c (ηM → +∞ there): approach it with shorter steps, so that
            # the trace leaves through the top of the window (ηM > cap) and every level below is
            # bracketed by two samples; at the smallest step the end is "K->0" — or
            # "resonance" where the level went through 0 at a body's resonance (undamped)
            self._reject("K<=0")
            if w.h * 0.3 < self.H_MIN:
                if self.problem.crosses_resonance(e.q, en.q):
                    return w.samples, "resonance", e.af
                r = self.asymptote_K0(e.af, e.q)
                return w.samples, "K->0", (r[0] if r is not None else e.af)
            w.h *= 0.3
            return None
        tn = self._checked_tangent(w, xp, en)
        if tn is None:
            return self._shrink_or_restart(w)
        end = self._cross_slices(w, en, tn, slices, on_cross) or self._leave_window(w, en)
        if end is not None:
            return end
        sn = self.sample(en)
        if not math.isfinite(sn.eta_M):  # pragma: no cover - Re K > 0 was checked above
            r = self.asymptote_K0(e.af, e.q)
            return w.samples, "K->0", (r[0] if r is not None else e.af)
        if sn.eta_M > self.eta_cap:
            w.samples.append(sn)
            kind, a_end = self.classify_exit(e, en)
            return w.samples, kind, a_end
        return self._accept(w, en, tn, sn, its)

    def _checked_tangent(self, w, xp, en):
        """The tangent at the corrected point ``en``, or None when the step is rejected: no point,
        no tangent, a turn of more than ~14°, a corrector that moved more than h/2, or a chord
        whose midpoint is off the curve (a jump to a neighbouring branch)."""
        e, t, lam = w.e, w.t, w.lam
        if en is None:
            self._reject("newton")
            return None
        tn = self.tangent(en, lam, t)
        if tn is None:
            self._reject("tangent")
            return None
        cosang = lam * lam * tn[0] * t[0] + tn[1] * t[1]
        dist = math.hypot(lam * (en.A - xp[0]), en.v - xp[1])
        if cosang < 0.97 or dist > 0.5 * w.h + 1e-12:
            self._reject("angle" if cosang < 0.97 else "dist")
            return None
        # no jump to a neighbouring curve: the chord midpoint must lie next to the curve
        # (|G| ≈ |∇G| κ h²/8 for a smooth arc with κh ≤ 0.25)
        em = self.ev(0.5 * (e.A + en.A), 0.5 * (e.v + en.v), e.ref)
        chord = math.hypot(lam * (en.A - e.A), en.v - e.v)
        grad = math.hypot(e.GA / lam, e.Gv)
        if em is None or abs(em.G) > 0.05 * grad * chord + em.tol:
            self._reject("jump")
            return None
        return tn

    def _cross_slices(self, w, en, tn, slices, on_cross):
        """Match the step e → en against every slice it crosses (``on_cross``); the end of the
        trace when a crossing closes it or joins another branch, else None."""
        e, t = w.e, w.t
        a_old, a_new = e.af, en.af
        if a_new > a_old:
            js = np.nonzero((slices > a_old) & (slices <= a_new))[0]
        else:
            js = np.nonzero((slices < a_old) & (slices >= a_new))[0][::-1]
        for j in js:
            aj = float(slices[j])
            if aj < self.lo or aj > self.hi:
                continue
            fr = (aj - a_old) / (a_new - a_old)
            v_lin = e.v + fr * (en.v - e.v)
            ec = self.correct_fixed_alpha(aj / S_ALPHA, v_lin, e.ref, rtol=MATCH_RTOL)
            if ec is None and t[0] * tn[0] < 0:
                # the curve turns in α inside this segment (a fold): the chord may cross a
                # slice the curve never reaches — nothing to match there
                continue
            if ec is None:
                # interpolated point (matched with a looser tolerance)
                q_lin = e.q + fr * (en.q - e.q)
                sc = TraceSample(aj, q_lin, math.nan, e.Kq.imag > 0 and 1 or -1, 0j,
                                 q_tol=max(1e-3 * q_lin, 1.5 * abs(en.q - e.q)))
            else:
                sc = self.sample(ec)
            res = on_cross(int(j), sc, len(w.samples))
            if res == "join":
                w.samples.append(sc)
                return w.samples, "joined", aj
            if res:
                w.samples.append(sc)
                return w.samples, "closed", aj
        return None

    def _leave_window(self, w, en):
        """The end of the trace where the step e → en leaves the α-window, else None."""
        e = w.e
        a_old, a_new = e.af, en.af
        if not (a_new < self.lo or a_new > self.hi):
            return None
        ab = self.lo if a_new < self.lo else self.hi
        fr = (ab - a_old) / (a_new - a_old)
        eb = self.correct_fixed_alpha(ab / S_ALPHA, e.v + fr * (en.v - e.v), e.ref, rtol=MATCH_RTOL)
        if eb is not None:
            w.samples.append(self.sample(eb))
        return w.samples, ("alpha_min" if ab == self.lo else "alpha_max"), ab

    def _accept(self, w, en, tn, sn, its):
        """Accept the step: the new sample, the accuracy level (down after a good run, up when
        the trace crawls), the next step length and metric, and the reference branch point of
        the coordinates.  The end "stalled" when the trace crawls at the highest accuracy."""
        w.orient = w.orient or self.orientation_of(w, en, tn, sn.sign)
        w.e, w.t = en, tn
        w.samples.append(sn)
        # back to cheaper values of K once the trace has gone on well at a raised accuracy
        w.accepted += 1
        if self.level > 0 and w.accepted >= DEESCALATE_AFTER:
            self._set_level(self.level - 1)
            w.accepted = 0
        # crawling (steps accepted but no progress, e.g. at the noise floor of K inside a
        # crossing core at very low damping): raise the accuracy, or give up (stalled)
        samples = w.samples
        if len(samples) > 400 and len(samples) % 100 == 0:
            s_old = samples[-400]
            if abs(sn.alpha - s_old.alpha) < 1e-9 * sn.alpha and abs(math.log(sn.q / s_old.q)) < 1e-7:
                if not self._set_level(self.level + 1):
                    return samples, "stalled", en.af
        grow = 2.0 if its <= 2 else (1.5 if its == 3 else (1.0 if its == 4 else 0.6))
        w.h = min(self.H_MAX, w.h * grow)
        self._rescale(w)
        self._move_reference(w)
        return None

    def _rescale(self, w):
        """Follow the metric scale λ (thin folds, α-widths ≪ 1e-6, are round in (λA, v)), at
        most a factor 4 a step; the tangent and step length are carried over."""
        lam_new = self.metric_scale(w.e)
        lam_new = min(max(lam_new, w.lam / 4), 4 * w.lam)
        if lam_new != w.lam:
            t = w.t
            n = math.hypot(lam_new * t[0], t[1])
            w.h = w.h * n / math.hypot(w.lam * t[0], t[1])
            w.t = (t[0] / n, t[1] / n)
            w.lam = lam_new

    def _move_reference(self, w):
        """The reference branch point of the coordinates follows the trace (and switches to
        another branch point when it is much closer)."""
        e = w.e
        old_ref = e.ref
        cur = self.ref_point(e.af, old_ref[0])
        bid_c, qb_c, _dq_c = self.nearest(e.af, e.q)
        if cur is None or (bid_c != old_ref[0] and abs(qb_c - e.q) < 0.7 * abs(cur[0] - e.q)):
            new_ref = self.make_ref(e.af, e.q)
        else:
            da_ = e.af - old_ref[3]
            d2 = (cur[1] - old_ref[2]) / da_ if abs(da_) > 1e-9 * max(e.af, 1e-3) else old_ref[4]
            new_ref = (old_ref[0], cur[0], cur[1], e.af, d2)
        vn, w.t = self.transform_tangent(e, w.t, new_ref, w.lam)
        w.e = dataclasses.replace(e, v=vn, ref=new_ref)
