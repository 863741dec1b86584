"""Branch points followed along a trace: the singular branch points near the positive real
q-axis, tracked in α with stable ids (the reference points of the continuation's coordinates)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from .branch_points import bp_newton_table, branch_points_full, d3_table, singular_flags
from .settings import VIRTUAL_W

class BranchPointTrack:
    """Singular branch points near the positive real q-axis, followed in α with stable ids
    (Newton on the d3 table from a first-order prediction; re-isolated exactly when a point
    jumps or the α step is large).

    Examples
    --------
    The singular branch points of Case 4 at α = 0.5, then followed to α = 0.51 with their ids:

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> t = BranchPointTrack(P)
    >>> t.at(0.5); ids = list(t.ids); t.at(0.51)
    >>> list(t.ids) == ids, bool(np.all(t.q.real > 0))
    (True, True)
    """

    def __init__(self, params):
        self.params = params
        self.T = d3_table(params)
        self.alpha = None
        self.q = np.zeros(0, complex)
        self.p = np.zeros(0, complex)
        self.dq = np.zeros(0, complex)
        self.ids = np.zeros(0, int)
        self._next = 0

    def _exact(self, af):
        qs, ps, sing = branch_points_full(self.params, Fraction(af))
        q, p = np.array(qs, dtype=complex), np.array(ps, dtype=complex)
        keep = (np.isfinite(p) & (q.real > 0) & (np.abs(q.imag) < 0.5 * np.abs(q))
                & np.array(sing, bool) & (np.abs(q.imag) > 1e-13 * np.abs(q)))
        if keep.any():
            p, q, _ok, dq = bp_newton_table(self.T, af, p[keep], q[keep])
            return p, q, dq
        return p[:0], q[:0], q[:0]

    def _set(self, af, p, q, dq, ids, im0=None):
        if im0 is None:
            im0 = np.abs(q.imag)
        # a collision followed by Newton may slide onto a non-singular partner (two poles on the
        # same side): re-validate when |Im q_b| has changed by more than a factor 1.5
        chk = (np.abs(q.imag) < im0 / 1.5) | (np.abs(q.imag) > 1.5 * im0)
        if chk.any():
            keep = np.ones(q.size, bool)
            k = np.nonzero(chk)[0]
            keep[k] = (singular_flags(self.params, af, q[k], p[k])
                       & (np.abs(q[k].imag) > 1e-13 * np.abs(q[k])))
            im0[k] = np.abs(q[k].imag)
            p, q, dq, ids, im0 = p[keep], q[keep], dq[keep], ids[keep], im0[keep]
        self.alpha, self.p, self.q, self.dq, self.ids, self.im0 = af, p, q, dq, ids, im0

    def at(self, af):
        if self.alpha is None:
            p, q, dq = self._exact(af)
            ids = np.arange(self._next, self._next + q.size)
            self._next += q.size
            self._set(af, p, q, dq, ids)
            return
        if af == self.alpha:
            return
        good = np.zeros(self.q.size, bool)
        if self.q.size and abs(af - self.alpha) <= 0.02:
            qpred = self.q + self.dq * (af - self.alpha)
            p, q, ok, dq = bp_newton_table(self.T, af, self.p, qpred)
            tol = 2 * np.abs(qpred - self.q) + 0.05 * np.abs(self.q.imag) + 1e-15
            good = (ok & (np.abs(q - qpred) <= tol) & np.isfinite(q)
                    & (np.abs(q.imag - qpred.imag) <= 0.5 * np.abs(qpred.imag)))
            if good.all():
                self._set(af, p, q, dq, self.ids, self.im0.copy())
                return
        # re-isolate and match the old ids by prediction
        p2, q2, dq2 = self._exact(af)
        qpred = self.q + self.dq * (af - self.alpha) if self.q.size else self.q
        ids2 = np.full(q2.size, -1)
        used = set()
        for k in np.argsort(np.abs(qpred.imag)) if qpred.size else []:
            if q2.size == 0:
                break
            d = np.abs(q2 - qpred[k])
            j = int(np.argmin(d))
            if j not in used and d[j] <= 2 * abs(qpred[k] - self.q[k]) + 0.5 * abs(self.q[k].imag) + 1e-12:
                ids2[j] = self.ids[k]
                used.add(j)
        for j in range(q2.size):
            if ids2[j] < 0:
                ids2[j] = self._next
                self._next += 1
        self._set(af, p2, q2, dq2, ids2)

    def get(self, af, bid):
        """(q_b, dq_b/dα) of branch point ``bid`` at α, or None if it is not followed any more."""
        self.at(af)
        k = np.nonzero(self.ids == bid)[0]
        if k.size == 0:
            return None
        return complex(self.q[k[0]]), complex(self.dq[k[0]])

    def nearest(self, af, q_real):
        """(id, q_b, dq_b/dα) of the branch point nearest to the real point q (id −1: the virtual
        reference at the origin, q_b = i·1e-6, when it is nearer)."""
        self.at(af)
        best = (-1, 1j * VIRTUAL_W, 0j)
        dbest = abs(q_real - 1j * VIRTUAL_W)
        for k in range(self.q.size):
            d = abs(q_real - self.q[k])
            if d < dbest:
                dbest = d
                best = (int(self.ids[k]), complex(self.q[k]), complex(self.dq[k]))
        return best

def nearest_reference(track, poles, af, q):
    """(id, q_b, dq_b/dα) of the reference nearest to the real point q: a branch point of K
    followed by ``track``, the virtual origin (id −1), or one of the vehicle's ``poles`` (ids
    −2, −3, …; fixed in α)."""
    best = track.nearest(af, q)
    for k, z in enumerate(poles):
        if abs(q - z) < abs(q - best[1]):
            best = (-2 - k, z, 0j)
    return best


def reference_point(track, poles, af, bid):
    """(q_b, dq_b/dα) of reference ``bid`` at α (None when the track does not follow that branch point at α)."""
    if bid >= 0:
        return track.get(af, bid)
    if bid == -1:
        return 1j * VIRTUAL_W, 0j
    return poles[-2 - bid], 0j
