"""Joining the complete slice scans into curves: every seed point traced both ways by continuation
(:class:`~trackstab_exact.instability.continuation.Tracer`) unless a trace passed it already,
each slice crossing matched to that slice's points."""

from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np

from .continuation import TraceSample, Tracer
from .problem import RIGID
from .settings import UNRESOLVED_ENDS


@dataclass(frozen=True)
class _Curve:
    """A traced curve before clipping: its samples in order, how its two ends ended, the α where
    they did, and whether it closed on its seed."""

    samples: list
    ends: tuple
    end_alpha: tuple
    closed: bool


@dataclass
class _SeedTrace:
    """Bookkeeping of one seed's traces (direction "f" forward, "b" backward): the slice points
    each direction crossed with their sample index, the earlier curve it joined, the sample
    offset of the pieces traced so far, and where a forward trace that came round a loop past its
    seed (at a fold, where a step's crossing of the seed's slice is not matched) first crossed
    the slice point it closed on (``again``)."""

    seed: tuple
    cid: int
    hits: dict = field(default_factory=lambda: {"f": [], "b": []})
    joined: dict = field(default_factory=dict)
    offset: dict = field(default_factory=lambda: {"f": 0, "b": 0})
    again: int | None = None


class Joiner:
    """Joins the slice scans into curves: each seed point is traced both ways unless a trace
    passed it already; every crossing of another slice is matched to that slice's points, so a
    scanned point belongs to one curve; a trace that reaches a point of a curve that stalled is
    glued onto it (no duplicate)."""

    def __init__(self, params, lo, hi, emax, data, cap, problem=RIGID):
        self.data, self.emax = data, emax
        self.slices = np.array([float(d.alpha) for d in data])
        self.tracer = Tracer(params, lo, hi, cap * emax, problem=problem)
        self.tracer.q_cap = 4 * max((d.q_max for d in data), default=math.inf)
        self.gaps = np.diff(self.slices) if self.slices.size > 1 else np.array([0.0])
        self.n_unmatched = 0
        self.unmatched_at, self.added_at = [], []
        self.curves = []
        self.owner = {}   # (slice, point) -> (curve id, index in that curve's samples)

    def is_seed(self, j, k):
        """A point of slice j inside the window, or above it with an ηM-slope that could bring it
        in before the next slice."""
        e = self.data[j].eta_M[k]
        if 0 < e <= self.emax:
            return True
        if e > self.emax:
            g = self.gaps
            gap = max(g[j - 1] if j > 0 else 0.0, g[j] if j < len(g) else 0.0)
            return e - abs(self.data[j].deta_dalpha[k]) * gap <= self.emax
        return False

    def seeds(self):
        return [(j, k) for j in range(len(self.data)) for k in range(len(self.data[j].q))
                if self.is_seed(j, k)]

    def _closest_point(self, dd, s, loose):
        """The point of slice ``dd`` that the crossing ``s`` matches (in q, and in the sign of
        d Im K/dq: the two arms of a fold lie close together but cross with opposite signs)."""
        best, bd = None, math.inf
        for kk, qk in enumerate(dd.q):
            # an interpolated crossing is known to within the q-extent of its segment
            tol = max(1e-5 * dd.rho[kk], 1e-10 * qk) if not loose else s.q_tol
            dist = abs(s.q - qk)
            if dist <= tol and dist < bd and (loose or dd.sign[kk] == s.sign):
                best, bd = kk, dist
        return best

    def _no_match(self, dd, s, loose):
        """Record a crossing that matches no point of its slice."""
        if loose:
            if any(abs(s.q - qk) <= 10 * s.q_tol for qk in dd.q):
                return  # an interpolated crossing near the slice's points
            self.n_unmatched += 1
            self.unmatched_at.append((float(dd.alpha), float(s.q), math.nan))
        elif 0 < s.eta_M <= self.emax:
            # a converged crossing is a verified zero of Im K on the slice that the scan missed
            # (two roots at the tip of a fold can lie closer than its grid resolves): the trace
            # is the better record there, kept as "added"
            self.added_at.append((float(dd.alpha), float(s.q)))

    def on_cross(self, st, piece):
        """The ``on_cross`` callback of :meth:`Tracer.run` for one direction of one seed."""
        def cross(jj, s, n_done):
            n_done = n_done + st.offset[piece]
            dd = self.data[jj]
            loose = not math.isfinite(s.eta_M)
            best = self._closest_point(dd, s, loose)
            if best is None:
                self._no_match(dd, s, loose)
                return False
            key = (jj, best)
            if key == st.seed:
                return n_done >= 3 and not loose  # back at the seed after a tour: closed
            if piece == "f" and not loose:
                st.again = _tour_start(st.hits["f"], key, n_done)
                if st.again is not None:
                    return True
            if key in self.owner and self.owner[key][0] != st.cid:
                st.joined[piece] = self.owner[key]
                return "join"
            st.hits[piece].append((key, n_done))
            return False
        return cross

    def trace(self, st, piece, sign):
        """Trace one direction from the seed.  A trace that stalls even with ball arithmetic
        ends "stalled" there: the end is reported as an unresolved piece, never bridged."""
        j, k = st.seed
        d = self.data[j]
        S_, end, ae = self.tracer.run(float(d.alpha), d.q[k], sign, self.slices, self.on_cross(st, piece))
        st.offset[piece] = len(S_) - 1
        if not S_:
            S_ = [TraceSample(float(d.alpha), d.q[k], d.eta_M[k], d.sign[k], 0j)]
        return S_, end, ae

    def add_seed(self, j, k):
        """Trace the seed (j, k) both ways and record the curve (or glue it onto an earlier one)."""
        st = _SeedTrace((j, k), len(self.curves))
        S_f, end_f, a_f = self.trace(st, "f", +1)
        if end_f == "closed":
            S_f, at = _one_tour(S_f, st)
            self.curves.append(_Curve(S_f, ("closed", "closed"), (a_f, a_f), True))
            self.owner[(j, k)] = (st.cid, at(0))
            for key, i in st.hits["f"]:
                self.owner[key] = (st.cid, at(i))
            return
        S_b, end_b, a_b = self.trace(st, "b", -1)
        Lb = len(S_b)
        S = list(reversed(S_b))[:-1] + list(S_f) if S_b else list(S_f)
        off = Lb - 1 if S_b else 0
        curve = _Curve(S, (end_b, end_f), (a_b, a_f), False)
        idx = {(j, k): off}
        for key, i in st.hits["f"]:
            idx[key] = off + i
        for key, i in st.hits["b"]:
            idx[key] = max(0, Lb - 1 - i)
        if "f" not in st.joined and "b" in st.joined:  # glue the backward end: reverse the curve
            n = len(curve.samples) - 1
            curve = _Curve(curve.samples[::-1], curve.ends[::-1], curve.end_alpha[::-1], False)
            idx = {key: n - i for key, i in idx.items()}
        if self._glue(st, curve, idx):
            return
        self.curves.append(curve)
        for key, i in idx.items():
            self.owner[key] = (st.cid, i)

    def _glue(self, st, curve, idx):
        """A curve that joined one traced earlier at the first slice point past that curve's
        unresolved end (coming through the gap it left) is glued onto it; True when the curve
        needs no record of its own (glued, or a duplicate of parts of earlier curves: both its
        ends joined them).  A curve that met a stalled one between that one's ends is no
        continuation of it: it is kept as a piece of its own, and the stalled curve keeps its
        samples and its unresolved end."""
        target = st.joined.get("f", st.joined.get("b"))
        if target is None:
            return False
        c_old, m = target
        O, S = self.curves[c_old], curve.samples
        both = [st.joined[p][0] for p in ("f", "b") if p in st.joined]
        if len(both) == 2 and both[0] == both[1]:
            return True  # both ends on one curve: a piece of it traced again
        unresolved = [end in UNRESOLVED_ENDS for end in O.ends]
        # the samples of O that own slice points (O's own trace met them): only for a stalled O
        own = [i for cc, i in self.owner.values() if cc == c_old] if any(unresolved) else []
        if unresolved[1] and m == max(own):
            merged = O.samples[:m + 1] + list(reversed(S))[1:]
            new = _Curve(merged, (O.ends[0], curve.ends[0]), (O.end_alpha[0], curve.end_alpha[0]), False)
            for key, i in idx.items():
                self.owner[key] = (c_old, m + (len(S) - 1 - i))
        elif unresolved[0] and m == min(own):
            merged = S + O.samples[m + 1:]
            shift = len(S) - (m + 1)
            for key, (cc, i) in list(self.owner.items()):
                if cc == c_old:
                    self.owner[key] = (c_old, max(0, i + shift))
            for key, i in idx.items():
                self.owner[key] = (c_old, i)
            new = _Curve(merged, (curve.ends[0], O.ends[1]), (curve.end_alpha[0], O.end_alpha[1]), False)
        else:  # joined a complete curve: keep this one as a separate (short) piece
            return curve.ends == ("joined", "joined")  # (a duplicate of parts of earlier curves)
        self.curves[c_old] = new
        return True


def _tour_start(hits, key, n_done) -> int | None:
    """The sample index of the first crossing of the slice point ``key`` by this trace when the
    trace has come round a tour: it crosses ``key`` now, at sample ``n_done``, right after the
    slice point it crossed right before ``key`` the first time — two crossings in a row repeated
    in order, three samples and two other slice points at least after the first ones (the chord
    of a step at a fold can cross a slice again next to the point just crossed, and next to the
    core of a crossing of singular frequencies the points of the ladder's slices lie so close in
    q that a branch passing by is matched to a point it crossed before: one repeated point is not
    a tour); None otherwise."""
    if not hits:
        return None
    prev = hits[-1][0]
    for k in range(len(hits) - 1):
        if hits[k][0] == prev and hits[k + 1][0] == key:
            if n_done - hits[k + 1][1] >= 3 and len(hits) - k - 2 >= 2:
                return hits[k + 1][1]
    return None


def _one_tour(S, st):
    """The samples ``S`` of a closed forward trace as one tour of its loop, and the map of the
    trace's sample indices into it: as traced when the trace closed on its seed; from the first
    crossing of the point it closed on (``st.again``) to the second when it came round past its
    seed (the samples before that first crossing were traced again in the second tour)."""
    if st.again is None:
        return S, lambda i: i
    n1 = st.again
    loop = [S[-1]] + list(S[n1:])
    period = len(loop) - 1
    return loop, lambda i: min(period, i - n1 + 1 if i >= n1 else i - n1 + 1 + period)
