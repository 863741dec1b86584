"""How a trace leaves the window: the asymptotes of a branch of Im Q = 0 where its level ηM
grows without bound — q → 0 (a branch meets the origin at a critical velocity) or Re Q → 0
(a zero of K + c for a rigid mass) — located so that the end of the branch is classified."""

from __future__ import annotations

import math

from trackstab_exact.equivalent_flexibility import PoleOnRealAxisError


class TraceExits:
    """The exits of :class:`~trackstab_exact.instability.continuation.Tracer` (a mixin: it uses
    the tracer's ``K3``, ``sample``, ``shift`` and ``q_cap``)."""

    def asymptote_q0(self, af):
        """α* with Im ∂K/∂q(0, 0; α*) = 0 near ``af`` (a branch meets q = 0, ηM → ∞).

        Examples
        --------
        Case 4 at damping 0.01: started next to its critical velocity CV2 ≈ 0.43695, the secant
        finds where Im ∂K/∂q(0, 0; α) vanishes:

        >>> from trackstab_exact.instability.continuation import Tracer
        >>> from trackstab_exact import TrackParams
        >>> P = TrackParams.preset("case4").with_damping("1e-2")
        >>> round(Tracer(P, 0.4, 0.6, 100).asymptote_q0(0.437), 8)
        0.44129513
        """
        def h(a):
            return self.K3(a, 0.0)[1].imag
        try:
            return self._secant_q0(h, af)
        except (PoleOnRealAxisError, ValueError):
            return None  # K undecidable on the way: the asymptote is left unclassified

    @staticmethod
    def _secant_q0(h, af):
        a0, a1 = af, af * (1 + 1e-6)
        h0, h1 = h(a0), h(a1)
        for _ in range(40):
            if h1 == h0:
                break
            a2 = a1 - h1 * (a1 - a0) / (h1 - h0)
            if not (a2 > 0 and abs(a2 - af) < 0.05):
                return None
            a0, h0, a1 = a1, h1, a2
            h1 = h(a1)
            if abs(a1 - a0) < 1e-14 * abs(a1):
                break
        return a1 if abs(a1 - af) < 0.05 else None

    def asymptote_K0(self, af, q):
        """(α0, q0) with K(0, q0; α0) + c = 0 near (af, q) (a branch through a zero of K + c,
        ηM → ±∞; c the contact compliance, 0 for the rigid contact)."""
        a = af
        for _ in range(40):
            if not (0 < q <= self.q_cap and a > 0):
                return None
            try:
                K, Kq, Ka = self.K3(a, q)
            except (PoleOnRealAxisError, ValueError):
                return None  # K undecidable on the way: the asymptote is left unclassified
            det = Ka.real * Kq.imag - Kq.real * Ka.imag
            if det == 0:
                return None
            Kr = K.real + self.shift
            da = (-Kr * Kq.imag + Kq.real * K.imag) / det
            dq = (-Ka.real * K.imag + Ka.imag * Kr) / det
            a, q = a + da, q + dq
            if abs(da) < 1e-14 * abs(a) and abs(dq) < 1e-14 * abs(q):
                break
        if abs(a - af) < 0.05 and q > 0:
            return a, q
        return None

    def classify_exit(self, e_old, e_new):
        s_old, s_new = self.sample(e_old), self.sample(e_new)
        dlq = math.log(s_new.q / s_old.q)
        k_old, k_new = s_old.K.real + self.shift, s_new.K.real + self.shift
        dlk = math.log(abs(k_new) / abs(k_old)) if k_old and k_new else 0.0
        if abs(2 * dlq) >= abs(dlk):
            a = self.asymptote_q0(s_new.alpha)
            return ("q->0", a if a is not None else s_new.alpha)
        r = self.asymptote_K0(s_new.alpha, s_new.q)
        return ("K->0", r[0] if r is not None else s_new.alpha)
