"""The plan of an atlas: the grid, its chunks (the tasks), their order, and the worker's task.

A :class:`AtlasPlan` is a small picklable value: the base parameters, the validated axes, the
ηM values, the quantities, the digits, the searched α-range, the chunk shape and the fixed
vehicle-side keywords of the mass computations (``kappa_c``; a vehicle axis varies them
instead).  A task is one chunk (a hyper-rectangular block of neighbouring grid points, aligned
with the Zarr chunks of the store), computed by :func:`compute_chunk` — a pure function of
``(plan, chunk id)``.

Order.  Chunks are submitted, and the points of a chunk computed, along a snake
(boustrophedon) path, so consecutive points are grid neighbours; the vehicle axes (``kappa_c``)
are the innermost (:func:`point_order`) and are split into chunks last (:func:`auto_chunks`),
and at one point every ηM is computed in a row.  Every answer on one track then finds that
track's complete slice scans made (K, and so the scans, are the track's; a vehicle only moves
the level): the scans of the α-slices and their branch points, and the raw scans of the slices
that count N by the argument principle, which count the next level without scanning again.
Each answer still traces its own lines at its own level, certifies its own crossing and states
its own completeness; the values are those of the answer computed alone (the scans are pure
functions of the track and the slice).
Warm starts of the α-search from a neighbour's answer are deliberately not used: the mass CV
is the *lowest* unstable α, so the range below a neighbour's answer must be shown stable
anyway, and that search is the whole cost; a neighbour's α could only be trusted, it cannot
skip work, and nothing in the atlas is trusted.
"""

from __future__ import annotations

import math
import os
import socket
import threading
import time
from dataclasses import dataclass

import numpy as np

from trackstab_exact.parameter_atlas.axes import VEHICLE_AXES, point_params, point_vehicle
from trackstab_exact.parameter_atlas.layout import STR, variables_for
from trackstab_exact.parameter_atlas.point import compute_point
from trackstab_exact.params import TrackParams, exact_text

__all__ = ["AtlasPlan", "ChunkResult", "compute_chunk", "auto_chunks", "snake", "point_order", "vehicle_positions"]

# rough cost of one answer (s) on one core, for the automatic chunk shape only
_COST = {"force_cv": 0.003, "mass_cv": 3.0, "intervals": 60.0}
_TARGET_CHUNK_SECONDS = 20.0
_MAX_CHUNK_POINTS = 4096
_MIN_CHUNKS = 16

# python-flint's working precision is process-global: one chunk at a time per process, even on
# a worker that was started with several threads
_PROCESS_LOCK = threading.Lock()


def snake(shape: tuple) -> list:
    """Every index of an array of ``shape`` once, consecutive ones differing by 1 in one place.

    >>> snake((2, 3))
    [(0, 0), (0, 1), (0, 2), (1, 2), (1, 1), (1, 0)]
    """
    if not shape:
        return [()]
    inner = snake(shape[1:])
    out = []
    for i in range(shape[0]):
        out.extend((i,) + t for t in (inner if i % 2 == 0 else reversed(inner)))
    return out


def vehicle_positions(dims: tuple) -> tuple:
    """The positions of the vehicle axes (:data:`~.axes.VEHICLE_AXES`) among the axis names ``dims``.

    >>> vehicle_positions(("kappa_b", "kappa_c"))
    (1,)
    """
    return tuple(k for k, d in enumerate(dims) if d in VEHICLE_AXES)


def point_order(shape: tuple, vehicle_dims: tuple = ()) -> list:
    """The points of a chunk of ``shape`` in the order they are computed: a snake over the track
    axes, and at each track point a snake over the vehicle axes (``vehicle_dims``, their
    positions), so that the points of one track follow each other.

    >>> point_order((2, 2), vehicle_dims=(0,))
    [(0, 0), (1, 0), (1, 1), (0, 1)]
    """
    perm = [k for k in range(len(shape)) if k not in vehicle_dims] + list(vehicle_dims)
    out = []
    for t in snake(tuple(shape[k] for k in perm)):
        j = [0] * len(shape)
        for k, i in zip(perm, t):
            j[k] = i
        out.append(tuple(j))
    return out


def auto_chunks(shape: tuple, quantities: tuple, n_eta: int, vehicle_dims: tuple = ()) -> tuple:
    """A chunk shape for ``shape``: about 20 s of work per chunk, at least 16 chunks if the grid
    has that many points, blocks as square as the grid allows.  The vehicle axes (positions
    ``vehicle_dims``) are kept whole, the track axes split to the target (a track's slice scans
    serve all its vehicles on one worker, the answers after its first at a fraction of the
    cost); they are split only where one track's vehicles exceed the largest chunk.  Depends
    only on the grid and the quantities (not on the cluster), so a rerun finds the same chunks.

    >>> auto_chunks((40, 8), ("mass_cv",), 1, vehicle_dims=(1,))
    (1, 8)
    """
    cost = sum(_COST[q] * (n_eta if q != "force_cv" else 1) for q in quantities)
    n_points = math.prod(shape)
    target = max(1, min(_MAX_CHUNK_POINTS, int(_TARGET_CHUNK_SECONDS / cost),
                        math.ceil(n_points / _MIN_CHUNKS)))
    c = list(shape)
    for dims, limit in (([k for k in range(len(c)) if k not in vehicle_dims], target),
                        (list(vehicle_dims), _MAX_CHUNK_POINTS)):
        while math.prod(c) > limit and any(c[k] > 1 for k in dims):
            i = max(dims, key=lambda k: c[k])
            c[i] = math.ceil(c[i] / 2)
    return tuple(c)


@dataclass(frozen=True)
class AtlasPlan:
    """Everything a worker needs to compute any chunk (small and picklable)."""

    base: TrackParams
    axes: tuple
    eta_M: tuple
    quantities: tuple
    digits: int
    alpha_range: tuple
    chunk_shape: tuple
    v_ref: float | None = None
    #: fixed vehicle-side keywords of the mass computations, as (name, Fraction) pairs
    #: (``(("kappa_c", κc),)`` for a contact spring; () for the rigid contact)
    vehicle: tuple = ()

    # ---------------------------------------------------------------- geometry
    @property
    def dims(self) -> tuple:
        return tuple(a.name for a in self.axes)

    @property
    def shape(self) -> tuple:
        return tuple(len(a.values) for a in self.axes)

    @property
    def n_points(self) -> int:
        return math.prod(self.shape)

    @property
    def chunk_grid(self) -> tuple:
        return tuple(math.ceil(n / c) for n, c in zip(self.shape, self.chunk_shape))

    @property
    def n_chunks(self) -> int:
        return math.prod(self.chunk_grid)

    def chunk_ids(self) -> list:
        """The chunk ids (index tuples in the chunk grid) in submission order (a snake)."""
        return snake(self.chunk_grid)

    def region(self, cid: tuple) -> tuple:
        """The grid slices of chunk ``cid``."""
        return tuple(slice(i * c, min((i + 1) * c, n)) for i, c, n in zip(cid, self.chunk_shape, self.shape))

    def region_shape(self, cid: tuple) -> tuple:
        return tuple(s.stop - s.start for s in self.region(cid))

    def params_at(self, index: tuple) -> TrackParams:
        vals = tuple(a.values[i] for a, i in zip(self.axes, index))
        return point_params(self.base, self.dims, vals)

    def vehicle_at(self, index: tuple) -> dict:
        """The vehicle-side keywords of the mass computations at grid point ``index``."""
        vals = tuple(a.values[i] for a, i in zip(self.axes, index))
        return point_vehicle(self.dims, vals, self.vehicle)

    @property
    def vehicle_dims(self) -> tuple:
        """The positions of the vehicle axes among the axes (:func:`vehicle_positions`)."""
        return vehicle_positions(self.dims)

    @property
    def has_contact_spring(self) -> bool:
        """Whether the mass computations have a contact spring κc (fixed or along an axis)."""
        return any(n == "kappa_c" for n, _ in self.vehicle) or "kappa_c" in self.dims

    @property
    def variables(self) -> tuple:
        return variables_for(self.quantities, self.v_ref is not None)

    # ---------------------------------------------------------------- settings
    def settings(self) -> dict:
        """The inputs that determine every stored number (JSON-able; exact values as strings).

        A fixed vehicle keyword adds its own entry (``"kappa_c": "100"``); without one the
        settings are those of an atlas of the rigid contact, so such stores resume unchanged."""
        out = {
            "base": repr(self.base),
            "axes": {a.name: a.exact_strings() for a in self.axes},
            "eta_M": [exact_text(e) for e in self.eta_M],
            "quantities": list(self.quantities),
            "digits": self.digits,
            "alpha_range": [exact_text(x) for x in self.alpha_range],
            "chunks": list(self.chunk_shape),
            "v_ref_mps": None if self.v_ref is None else repr(self.v_ref),
        }
        out.update((n, exact_text(v)) for n, v in self.vehicle)
        return out


@dataclass(frozen=True)
class ChunkResult:
    """One computed chunk: an array per data variable (region shape [+ nηM])."""

    cid: tuple
    arrays: dict
    seconds: float
    worker: str


def _empty(plan: AtlasPlan, shape: tuple) -> dict:
    n_eta = len(plan.eta_M)
    out = {}
    for v in plan.variables:
        s = shape + ((n_eta,) if v.per_eta else ())
        out[v.name] = np.full(s, v.fill, dtype=object if v.dtype is STR else v.dtype)
    return out


def _store_point(arr: dict, j: tuple, r, v_ref) -> None:
    arr["status"][j] = r.status
    arr["error"][j] = r.error
    arr["compute_seconds"][j] = r.seconds
    arr["cpu_seconds"][j] = r.cpu_seconds
    f = r.force
    if f is not None:
        arr["force_cv"][j], arr["force_cv_err"][j], arr["force_cv_p"][j] = f.alpha, f.alpha_err, f.p
        arr["force_cv_branch"][j], arr["force_cv_label"][j] = f.branch, f.label
        arr["force_resonances"][j], arr["force_cv_status"][j] = f.n_resonances, f.status
        if v_ref is not None:
            arr["force_cv_mps"][j] = f.alpha * v_ref
            arr["force_cv_kmh"][j] = f.alpha * v_ref * 3.6
    for k, m in enumerate(r.mass):
        jk = j + (k,)
        arr["mass_cv"][jk], arr["mass_cv_err"][jk], arr["mass_cv_q"][jk] = m.alpha, m.alpha_err, m.q
        arr["mass_cv_N"][jk], arr["mass_cv_guarantee"][jk], arr["mass_cv_status"][jk] = m.N, m.guarantee, m.status
        arr["mass_cv_completeness"][jk] = m.completeness
        if v_ref is not None:
            arr["mass_cv_mps"][jk] = m.alpha * v_ref
            arr["mass_cv_kmh"][jk] = m.alpha * v_ref * 3.6
    for k, c in enumerate(r.intervals):
        jk = j + (k,)
        arr["n_intervals"][jk], arr["n_intervals_checked"][jk], arr["intervals_status"][jk] = c.n, c.checked, c.status


def compute_chunk(plan: AtlasPlan, cid: tuple) -> ChunkResult:
    """Compute every point of chunk ``cid`` (the task a worker runs)."""
    cid = tuple(int(i) for i in cid)
    region = plan.region(cid)
    shape = plan.region_shape(cid)
    arr = _empty(plan, shape)
    t0 = time.perf_counter()
    with _PROCESS_LOCK:
        for j in point_order(shape, plan.vehicle_dims):
            index = tuple(s.start + i for s, i in zip(region, j))
            r = compute_point(plan.params_at(index), plan.quantities, plan.eta_M, plan.alpha_range,
                              plan.digits, plan.vehicle_at(index))
            _store_point(arr, j, r, plan.v_ref)
    return ChunkResult(cid, arr, time.perf_counter() - t0, f"{socket.gethostname()}:{os.getpid()}")

