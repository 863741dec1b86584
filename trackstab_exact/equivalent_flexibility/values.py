"""What the evaluators of K return: FlexibilityValues / FlexibilityInfo (vectorized),
FlexibilityPoint (one point), and the evaluation counters FLEXIBILITY_STATS."""

from __future__ import annotations

from fractions import Fraction
import dataclasses
from typing import ClassVar

import numpy as np

from trackstab_exact.params import short_text as _short
from trackstab_exact.results import ArrayResult, draw
from trackstab_exact.results import TableMixin
from trackstab_exact.core.caches import register


@dataclasses.dataclass
class _Stats:
    """Counters of the float path (module-level; reset with ``FLEXIBILITY_STATS.reset()``)."""

    float_points: int = 0
    fallback_points: int = 0
    continued_points: int = 0
    longdouble_points: int = 0
    shifted_points: int = 0
    eig_points: int = 0
    compiled_points: int = 0
    double_double_points: int = 0
    precision_calls: int = 0
    float_disc_points: int = 0

    def reset(self):
        for f in dataclasses.fields(self):
            setattr(self, f.name, 0)

    def as_dict(self):
        return dataclasses.asdict(self)


FLEXIBILITY_STATS = _Stats()
register("equivalent_flexibility.values: evaluation counters", FLEXIBILITY_STATS.reset)


@dataclasses.dataclass(frozen=True)
class FlexibilityInfo:
    """How float-mode values were obtained (``return_info=True``).

    Attributes
    ----------
    rel_error : ndarray of float
        A-posteriori relative error estimate of the returned value per point (for tier 3 the
        guaranteed 10^-fallback_digits).
    rel_error_float64 : ndarray of float
        The float64 (tier 1) estimate, before any fallback.
    fallback : ndarray of bool
        True where the point was recomputed in precision mode (``fallback_digits`` digits).
    tier : ndarray of int8
        1 float64, 2 longdouble (float64 estimate above rtol), 3 precision mode.
    min_im_margin : ndarray of float
        min_k |Im p_k| / (root error estimate) — how clearly the poles' sides were decided
        (float64 tier; sides are accepted from 4 on).
    min_separation : ndarray of float
        min_k (distance to the nearest other pole) / (root error estimate) (accepted from 50 on).
    cancellation : ndarray of float
        Σ|residue terms| / |Σ residue terms|.
    fallback_digits : int
    """

    rel_error: np.ndarray
    rel_error_float64: np.ndarray
    fallback: np.ndarray
    min_im_margin: np.ndarray
    min_separation: np.ndarray
    cancellation: np.ndarray
    fallback_digits: int
    tier: np.ndarray = None

    guarantee: ClassVar[str] = ("a-posteriori: rel_error is each point's error estimate from its own "
                                "evaluation (at tier 3 the radius of a ball)")

    @property
    def n_fallback(self) -> int:
        return int(np.count_nonzero(self.fallback))


class FlexibilityValues(ArrayResult, TableMixin):
    """Float-mode K(ξ, q) on arrays (result of :func:`flexibility`): a complex numpy array that
    also prints (q, α, Re K, Im K; long arrays by head and tail), converts (``to_frame()``,
    ``to_csv()``) and plots (:meth:`plot`).  ``values`` is the bare array; arithmetic and numpy
    functions give plain arrays.
    """

    guarantee: ClassVar[str] = ("a-posteriori: each value's estimated relative error is at most rtol "
                                "(float64, longdouble or ball tier per point; see FlexibilityInfo)")

    def _columns(self):
        m = self._meta
        K = self.values.ravel()
        q = np.broadcast_to(np.asarray(m["q"]), self.shape).ravel()
        a = np.broadcast_to(np.asarray(m["alpha"], dtype=float), self.shape).ravel()
        return a, q, K

    def _n_records(self) -> int:
        return int(self.size)

    def _records_at(self, idx) -> list[dict]:
        a, q, K = self._columns()
        real_q = not np.iscomplexobj(q) or np.all(np.imag(q) == 0)
        return [{"alpha": float(a[i]), "q": float(np.real(q[i])) if real_q else complex(q[i]),
                 "Re K": float(K[i].real), "Im K": float(K[i].imag)} for i in idx]

    def table_rows(self) -> list[dict]:
        return self._records_at(range(self.size))

    @property
    def table_title(self) -> str:  # type: ignore[override]
        return f"K(ξ={_short(Fraction(self._meta['xi']))}, q) (Eq. 37) for {self._meta['params']}"

    def plot(self, ax=None, title=None):
        """Re K and Im K against q (or against α when q is fixed)."""
        a, q, K = self._columns()
        x = np.real(q) if np.ptp(np.real(q)) > 0 or np.ptp(a) == 0 else a
        fig = draw("plot_flexibility", x, K, title=title or self.table_title, ax=ax)
        if x is a:
            fig.axes[-1].set_xlabel("α")
        return fig


@dataclasses.dataclass(frozen=True)
class FlexibilityPoint:
    """K(ξ, q), ∂K/∂q and ∂K/∂α at one point, from :func:`flexibility_point`.

    Attributes
    ----------
    K, Kq, Ka : complex
        K and its analytic q- and α-derivatives (Eq. 37 by residues).
    rel_error : float
        Relative error bound of all three: the float tiers' a-posteriori estimate (first-order
        root error bounds, side and separation margins, residue errors, cancellation), or for
        tier 3 the radius of the ball result (10^-digits guaranteed).
    tier : int
        1 float64, 2 double-double (compiled, ξ = 0) or numpy longdouble, 3 ball arithmetic
        (python-flint).
    poles : numpy array of complex
        The poles p_k (float), a seed for the next point of a continuation.
    """

    K: complex
    Kq: complex
    Ka: complex
    rel_error: float
    tier: int
    poles: np.ndarray = dataclasses.field(repr=False, compare=False, default=None)

    @property
    def guarantee(self) -> str:
        return "certified ball" if self.tier == 3 else "a-posteriori estimate"
