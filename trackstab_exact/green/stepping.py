"""Step-by-step solution of Eqs. 115–117: beam convolution, mass, contact law (relaxed FFT history)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ContactProblem", "step_series"]

_BASE_BLOCK = 64


@dataclass(frozen=True)
class ContactProblem:
    """The mass and its contact: ηM, κc (None: rigid), the force ηC, Heaviside contact or linear
    spring, and the mass discretization ("cq": BDF2 as the beam; "product": exact double
    integration for a piecewise-linear force, Eq. 116)."""

    eta_M: float
    kappa_c: float | None
    eta_C: float
    unilateral: bool
    mode: str

    @classmethod
    def for_weights(cls, eta_M, kappa_c, eta_C, unilateral, weights: str) -> ContactProblem:
        """The problem with the mass discretization that matches the beam's ``weights``."""
        return cls(float(eta_M), None if kappa_c is None else float(kappa_c), float(eta_C),
                   bool(unilateral), "cq" if weights == "cq" else "product")


class _Stepper:
    """Step-by-step solution of Eqs. 115–117 with a fast history sum.

    w̃_n = 8 (Σ_{j<n} ω_{n−j} P_j + ω_0 P_n); the mass follows (ηM/2) z̃'' = ηC − P
    (mode "cq": BDF2 for the P-driven part, the constant force exactly — the same A-stable
    discretization as the beam; mode "product": exact double integration for a
    piecewise-linear P, Eq. 116); the contact law (Eq. 117) then gives P_n in closed form.
    The history Σ_{j<n} ω_{n−j} P_j is a divide-and-conquer ('relaxed') convolution: once the
    first half of a block [lo, hi) is solved, its effect on the second half is added with one
    FFT convolution (cyclic length hi − lo suffices: the wrap-around only reaches indices that
    are not used), and blocks of ``_BASE_BLOCK`` steps are done directly — O(N log² N).
    """

    def __init__(self, omega, dtau, problem: ContactProblem, n, bar):
        self.n = n
        B = _BASE_BLOCK
        L = B
        while L < n + 1:
            L *= 2
        self.L = L
        om = np.zeros(L)
        m = min(L, omega.size)
        om[:m] = omega[:m]
        self.om = om
        self.om_rev = om[B::-1].copy()          # om_rev[i] = om[B − i]
        self.ffts = {}
        self.acc = np.zeros(L)
        self.P = np.zeros(L)
        self.w = np.zeros(L)
        self.z = np.zeros(L)
        self.dt = dtau
        self.c2 = 2.0 / problem.eta_M
        self.kc2 = None if problem.kappa_c is None else problem.kappa_c / 2
        self.eC = problem.eta_C
        self.uni = problem.unilateral
        self.mode = problem.mode
        # mass state: "product": (z, v) of the whole mass; "cq": (y, v) with y'' = c2 P (BDF2)
        self.s1 = [0.0, 0.0]   # previous two y (cq) / z (product: last only)
        self.s2 = [0.0, 0.0]   # previous two v
        self.bar = bar

    def kernel_fft(self, size):
        f = self.ffts.get(size)
        if f is None:
            f = np.fft.rfft(self.om[:size])
            self.ffts[size] = f
        return f

    def solve(self, lo, hi):
        if hi - lo <= _BASE_BLOCK:
            self.base(lo, hi)
            return
        mid = (lo + hi) // 2
        self.solve(lo, mid)
        if mid <= self.n:
            size = hi - lo
            x = np.fft.rfft(self.P[lo:mid], n=size)
            c = np.fft.irfft(x * self.kernel_fft(size), n=size)
            self.acc[mid:hi] += c[mid - lo:]
            self.solve(mid, hi)

    def base(self, lo, hi):
        P, w, z, acc = self.P, self.w, self.z, self.acc
        om_rev, B = self.om_rev, _BASE_BLOCK
        om0 = self.om[0]
        dt, c2, kc2, eC, uni = self.dt, self.c2, self.kc2, self.eC, self.uni
        dot = np.dot
        top = min(hi, self.n + 1)
        y1, y2 = self.s1
        v1, v2 = self.s2
        cq = self.mode == "cq"
        if cq:
            cv = 2 * dt * c2 / 3
            cy = 2 * dt * cv / 3
            eCM = eC * c2 / 2
        else:
            cy = c2 * dt * dt / 6
        coef = 8 * om0 + cy
        for n in range(max(lo, 1), top):
            hist = acc[n] + (dot(P[lo:n], om_rev[B - (n - lo):B]) if n > lo else 0.0)
            if cq:
                v_k = (4 * v1 - v2) / 3
                y_k = (4 * y1 - y2) / 3 + (2 * dt / 3) * v_k
                t = n * dt
                zk = eCM * t * t - y_k
            else:
                Pm = P[n - 1]
                zk = y1 + dt * v1 + c2 * dt * dt * (eC / 2 - Pm / 3)
            dk = zk - 8 * hist
            if kc2 is None:
                Pn = dk / coef
            elif dk > 0 or not uni:
                Pn = kc2 * dk / (1 + kc2 * coef)
            else:
                Pn = 0.0
            P[n] = Pn
            w[n] = 8 * (hist + om0 * Pn)
            if cq:
                vn = v_k + cv * Pn
                yn = y_k + cy * Pn
                z[n] = zk - cy * Pn
                y2, y1 = y1, yn
                v2, v1 = v1, vn
            else:
                zn = zk - cy * Pn
                z[n] = zn
                v1 = v1 + c2 * dt * (eC - 0.5 * (Pm + Pn))
                y1 = zn
        self.s1 = [y1, y2]
        self.s2 = [v1, v2]
        if self.bar is not None:
            self.bar.update(max(0, top - lo))


def step_series(omega: np.ndarray, dt: float, n: int, problem: ContactProblem, bar=None):
    """(w, z, P) of Eqs. 115–117 on n steps of Δτ = dt with the beam weights ``omega``."""
    st = _Stepper(omega, dt, problem, n, bar)
    msg = ("the time stepping diverged (weights='exact'/'paper' are unstable for stiff contact "
           "springs; use weights='cq' or a smaller dtau)")
    try:
        with np.errstate(over="raise", invalid="raise", divide="raise", under="ignore"):
            st.solve(0, st.L)
    except FloatingPointError:
        raise ValueError(msg) from None
    if not np.all(np.isfinite(st.w[: n + 1])):
        raise ValueError(msg)
    return st.w[: n + 1].copy(), st.z[: n + 1].copy(), st.P[: n + 1].copy()
