"""Restarting a trace where its steps fail at the smallest length: a fresh reference branch point,
metric and tangent at the last point, the accuracy of K raised after two restarts, and the
direction of travel kept — by the orientation of the walk where the (α, q) plane cannot tell it.

Along a branch of Im Q = 0 traced one way, dα ∝ −∂(Im Q)/∂q (the tangent is the gradient turned
by a right angle), so sign(Δα)·sign(Im ∂Q/∂q) is the same at every step: the walk's orientation
(``orient`` of the walk).  At the tip of a hairpin next to a singular
frequency both arms leave the tip in the same direction of the (α, q) plane, and a fresh tangent
compared there may point back along the arm the trace came on; a trial step each way, far enough
to leave the tip, tells which one keeps the orientation."""

from __future__ import annotations

import numpy as np

from .bp_tracking import BranchPointTrack

#: trial step lengths (in the metric (λA, v)) at a restart: the first whose corrected point has a
#: tangent clear of the vertical (|λ dA| ≥ :data:`CLEAR`) decides the orientation
TRIAL_STEPS = (0.02, 0.05, 0.1, 0.2)
CLEAR = 0.1


class TraceRestarts:
    """The restarts of :class:`~trackstab_exact.instability.continuation.Tracer` (a mixin: it
    uses the tracer's ``make_ref``, ``coords``, ``correct_fixed_alpha``, ``corrector``,
    ``tangent``, ``metric_scale``, ``_phys_dir`` and ``_set_level``)."""

    def _shrink_or_restart(self, w):
        """After a rejected step: a shorter step; below the smallest step a restart from the last
        point (fresh reference, metric and tangent), after two restarts with a raised accuracy
        of K.  The (samples, "stalled", α) of the trace when nothing is left, else None."""
        w.h *= 0.3
        if w.h >= self.H_MIN:
            return None
        e = w.e
        if w.restarts >= 2:
            if not self._set_level(self.level + 1):
                return w.samples, "stalled", e.af
            w.restarts = 0
            w.accepted = 0
        w.restarts += 1
        self.track = BranchPointTrack(self.params)
        ref = self.make_ref(e.af, e.q)
        e2 = self.correct_fixed_alpha(e.A, self.coords(e.q, ref), ref)
        if e2 is None:
            return w.samples, "stalled", e.af
        lam2 = self.metric_scale(e2)
        t2 = self.tangent(e2, lam2)
        if t2 is None:
            return w.samples, "stalled", e.af
        # keep the direction of travel (compare in the physical (α, q) plane) ...
        d_old, d_new = self._phys_dir(e, w.t), self._phys_dir(e2, t2)
        if d_old[0] * d_new[0] + d_old[1] * d_new[1] < 0:
            t2 = (-t2[0], -t2[1])
        # ... and the walk's orientation where a trial step can tell it
        if w.orient and self._keeps_orientation(e2, t2, lam2, w.orient) is False:
            back = (-t2[0], -t2[1])
            if self._keeps_orientation(e2, back, lam2, w.orient):
                t2 = back
        w.e, w.t, w.lam, w.h = e2, t2, lam2, 1e-3
        return None

    def _keeps_orientation(self, e, t, lam, orient):
        """Whether a step from ``e`` along ``t`` keeps the orientation ``orient`` (True / False),
        from the first trial step (:data:`TRIAL_STEPS`) that reaches a point with a clear
        tangent; None when none does."""
        for h in TRIAL_STEPS:
            c, _its = self.corrector((e.A + h * t[0], e.v + h * t[1]), t, e.ref, lam)
            if c is None or c.af == e.af:
                continue
            tc = self.tangent(c, lam, t)
            if tc is None or abs(lam * tc[0]) < CLEAR:
                continue
            return int(np.sign(c.af - e.af)) * int(np.sign(c.Kq.imag)) == orient
        return None

    @staticmethod
    def orientation_of(w, en, tn, sign) -> int:
        """The orientation sign(Δα)·sign(Im ∂Q/∂q) of the accepted step w.e → en (tangent ``tn``,
        the new sample's ``sign``), or 0 where the step is too close to vertical to tell it."""
        if abs(w.lam * tn[0]) < CLEAR or en.af == w.e.af or not sign:
            return 0
        return int(np.sign(en.af - w.e.af)) * int(sign)
