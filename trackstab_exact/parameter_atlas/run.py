"""``atlas(...)``: the critical-velocity atlas on dask.distributed, stored as an xarray Dataset in Zarr."""

from __future__ import annotations

import contextlib
import dataclasses
import datetime as _dt
import json
import math
import os
import sys
import time
from fractions import Fraction

from trackstab_exact.core.numbers import real_arg, real_range, to_fraction
from trackstab_exact.parameter_atlas.axes import VEHICLE_AXES, check_axes, check_vehicle
from trackstab_exact.parameter_atlas.plan import AtlasPlan, auto_chunks, compute_chunk, vehicle_positions
from trackstab_exact.parameter_atlas.processes import check_main_guarded, interrupt_for_this_process_only
from trackstab_exact.parameter_atlas.point import QUANTITIES, STATUS_NAMES
from trackstab_exact.parameter_atlas.store import (SETTINGS_ATTR, ChunkWriter, check_settings, create_store,
                                                   done_chunks, open_atlas, read_settings, store_label, update_attrs)
from trackstab_exact.params import PhysicalScaling, TrackParams, exact_text
from trackstab_exact.progress import resolve as _resolve_progress
from trackstab_exact.errors import AtlasIncompleteError
from trackstab_exact.instability.settings import ETA_M_RANGE

__all__ = ["atlas", "AtlasIncompleteError"]

_METHOD = {
    "force_cv": "force_cv: critical_velocities, exact resultant route, every α certified by an Arb "
                "enclosure to `digits` digits (Sec. 3.3); lowest pair, its branch from the modal cubic",
    "mass_cv": "mass_cv: mass_critical_velocity for each eta_M, lowest unstable α in alpha_range, "
               "Newton in ball arithmetic at digits + 15 (Sec. 3.2)",
    "intervals": "intervals: unstable_intervals for each eta_M, maximal α-intervals of N > 0 in "
                 "alpha_range, counts confirmed by the argument principle (Secs. 3.2, 5.3)",
}
_CONTACT_METHOD = ("contact spring: mass_cv and intervals with kappa_c, the levels of "
                   "π − 2ηM q²(K + π/(2κc)) = 0, κc = k_c χ/k_f")



def require_extra() -> None:
    """Raise an ImportError naming the ``atlas`` extra when dask.distributed, xarray or zarr is
    missing (in one line: what is missing and what to install)."""
    try:
        import dask  # noqa: F401
        import distributed  # noqa: F401
        import xarray  # noqa: F401
        import zarr  # noqa: F401
    except ImportError as e:
        missing = getattr(e, "name", None) or str(e)
        raise ImportError(f"the atlas needs dask.distributed, xarray and zarr ({missing} cannot be imported): "
                          "pip install 'trackstab_exact[atlas]'") from e


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def _base(base):
    if isinstance(base, PhysicalScaling):
        return base.params, float(base.v_ref)
    if isinstance(base, TrackParams):
        return base, None
    raise ValueError(f"base must be a TrackParams (a preset or TrackParams.from_physical(...).params) or the "
                     f"PhysicalScaling from TrackParams.from_physical, got {type(base).__name__}")


def _quantities(quantities) -> tuple:
    if isinstance(quantities, str):
        quantities = (quantities,)
    q = tuple(quantities)
    if not q:
        raise ValueError(f"quantities is empty: choose from {', '.join(QUANTITIES)}")
    bad = [x for x in q if x not in QUANTITIES]
    if bad:
        raise ValueError(f"unknown quantity {bad[0]!r}; choose from {', '.join(QUANTITIES)}")
    if len(set(q)) != len(q):
        raise ValueError(f"quantities has a repeated entry: {list(q)}")
    return tuple(x for x in QUANTITIES if x in q)  # canonical order


def _eta_M(eta_M, quantities) -> tuple:
    if not any(q in quantities for q in ("mass_cv", "intervals")):
        return ()
    if isinstance(eta_M, (str, int, float, Fraction)) or not hasattr(eta_M, "__len__"):
        eta_M = (eta_M,)
    if len(eta_M) == 0:
        need = [q for q in quantities if q != "force_cv"]
        raise ValueError(f"quantities {need} need the mass ratio: give eta_M=(60,) (one or more values), or "
                         "quantities=('force_cv',)")
    vals = tuple(real_arg(e, "eta_M", positive=True) for e in eta_M)
    lo, hi = ETA_M_RANGE
    outside = [exact_text(v) for v in vals if not lo <= v <= hi]
    if outside:
        raise ValueError(f"eta_M = {', '.join(outside)} outside the supported range [{float(lo):g}, {float(hi):g}] "
                         "of the instability analysis")
    if any(not a < b for a, b in zip(vals, vals[1:])):
        raise ValueError(f"eta_M values must be strictly increasing, got {[exact_text(v) for v in vals]}")
    return vals


def _check_damped(base: TrackParams, axes: tuple, quantities: tuple) -> None:
    if not any(q in quantities for q in ("mass_cv", "intervals")):
        return
    ax = {a.name: a for a in axes}
    if "damping" in ax:
        if ax["damping"].values[0] <= 0:
            raise ValueError("the mass CV and the intervals need damping > 0: the damping axis starts at 0")
    elif not all(e > 0 for e in base.damping):
        raise ValueError(f"the mass CV and the intervals need damping > 0 (ηp, ηb, ηf), got "
                         f"{', '.join(exact_text(e) for e in base.damping)}: give a damping (e.g. 1e-4) or a "
                         "damping axis")


def _vehicle(kappa_c, axes: tuple, quantities: tuple) -> tuple:
    """The fixed vehicle keywords as (name, Fraction) pairs; refuses a keyword that is also an
    axis, and a vehicle parameter (fixed or an axis) in an atlas without a mass quantity."""
    fixed = () if kappa_c is None else (("kappa_c", check_vehicle("kappa_c", kappa_c)),)
    dims = [a.name for a in axes]
    for name, _ in fixed:
        if name in dims:
            raise ValueError(f"{name}= and a {name} axis exclude each other: give the contact spring once")
    used = [n for n, _ in fixed] + [d for d in dims if d in VEHICLE_AXES]
    if used and not any(q in quantities for q in ("mass_cv", "intervals")):
        raise ValueError(f"{used[0]} (the contact spring of the moving mass) needs a mass quantity: add "
                         "'mass_cv' or 'intervals' to quantities (the force CV does not depend on it)")
    return fixed


def _digits(digits) -> int:
    if isinstance(digits, bool) or not isinstance(digits, int) or not 1 <= digits <= 100:
        raise ValueError(f"digits must be an integer from 1 to 100, got {digits!r}")
    return digits


def _chunks(chunks, dims: tuple, shape: tuple, quantities, n_eta) -> tuple:
    if chunks is None:
        return auto_chunks(shape, quantities, n_eta, vehicle_positions(dims))
    if isinstance(chunks, bool):
        raise ValueError(f"chunks must be None, an int, a mapping or a sequence, got {chunks!r}")
    if isinstance(chunks, int):
        c = (chunks,) * len(dims)
    elif hasattr(chunks, "items"):
        bad = set(chunks) - set(dims)
        if bad:
            raise ValueError(f"chunks names unknown axes {sorted(bad)}; the axes are {list(dims)}")
        c = tuple(chunks.get(d, n) for d, n in zip(dims, shape))
    else:
        c = tuple(chunks)
        if len(c) != len(dims):
            raise ValueError(f"chunks has {len(c)} entries for {len(dims)} axes {list(dims)}")
    if any(isinstance(x, bool) or not isinstance(x, int) or x < 1 for x in c):
        raise ValueError(f"chunk sizes must be integers >= 1, got {list(c)}")
    return tuple(min(x, n) for x, n in zip(c, shape))


def _call_text(base, axes, damping, eta_M, quantities, digits, chunks, alpha_range, vehicle=()) -> str:
    ax = ", ".join(f"{a.name!r}: [{', '.join(a.exact_strings())}]" for a in axes)
    etas = [exact_text(e) for e in eta_M]
    fixed = "".join(f", {n}={exact_text(v)!r}" for n, v in vehicle)
    return (f"trackstab_exact.atlas({base!r}, {{{ax}}}, damping={damping!r}, eta_M={etas}, "
            f"quantities={quantities}, digits={digits}, chunks={chunks!r}, "
            f"alpha_range=({exact_text(alpha_range[0])}, {exact_text(alpha_range[1])}){fixed})")


def _cpu_count() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


#: dask settings of the LocalCluster the atlas starts (recommended for any atlas cluster; README,
#: "Many machines"): the malloc trim threshold of 64 KiB that dask's nanny sets in its workers'
#: environment costs this allocation-heavy arithmetic (python-flint, mpmath) about 12 % (measured:
#: 16.6 s against 14.8 s for four mass-CV points), the workers' statistical profiler about 2 %.
WORKER_CONFIG = {
    "distributed.nanny.pre-spawn-environ": {"OMP_NUM_THREADS": 1, "MKL_NUM_THREADS": 1, "OPENBLAS_NUM_THREADS": 1},
    "distributed.worker.profile.enabled": False,
}


@contextlib.contextmanager
def _unpoisoned_environ():
    """While the atlas' own workers live: no MALLOC_TRIM_THRESHOLD_ = 65536 in this process'
    environment.  dask's nanny writes its pre-spawn settings into the environment of the process
    that starts it, for good, so an earlier default LocalCluster in the same process would hand
    that value to every worker spawned later; a value set to anything else is left alone."""
    key = "MALLOC_TRIM_THRESHOLD_"
    old = os.environ.get(key)
    if old == "65536":
        del os.environ[key]
    try:
        yield
    finally:
        if old == "65536":
            os.environ[key] = old


def _check_client(client, workers) -> None:
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    if client is None:
        return
    if workers is not None:
        raise ValueError("workers= only sizes the LocalCluster started when client is None; an existing "
                         "cluster keeps its own workers")
    from distributed import Client

    if not isinstance(client, (str, Client)):
        raise ValueError(f"client must be None, a scheduler address ('tcp://host:8786') or a "
                         f"distributed.Client, got {type(client).__name__}")


def _connect(client, workers, stack):
    """(client, own_cluster, own_client): start a LocalCluster when ``client`` is None."""
    import dask
    from distributed import Client, LocalCluster

    if client is None:
        stack.enter_context(dask.config.set(WORKER_CONFIG))  # for the workers' whole life (restarts too)
        stack.enter_context(_unpoisoned_environ())
        n = workers if workers is not None else _cpu_count()
        with interrupt_for_this_process_only():
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                                   silence_logs=40)
        return Client(cluster), cluster, True
    if isinstance(client, str):
        return Client(client, timeout="60s"), None, True
    return client, None, False


def _check_threads(client) -> None:
    many = {w: n for w, n in client.nthreads().items() if n != 1}
    if many:
        w, n = next(iter(many.items()))
        raise ValueError(f"worker {w} runs {n} threads: the atlas needs one thread per worker process "
                         "(python-flint's working precision is process-global); start workers with "
                         "--nthreads 1 (dask worker ADDR --nthreads 1 --nworkers N)")


def atlas(base, axes, *, damping, eta_M=(), quantities=("force_cv", "mass_cv"), store=None, client=None,
          digits=12, chunks=None, progress=None, alpha_range=(Fraction(1, 20), 5), workers=None,
          kappa_c=None, _on_chunk=None, _command=None):
    """The critical-velocity atlas over a grid of track parameters, on dask.distributed, in Zarr.

    Parameters
    ----------
    base : TrackParams or PhysicalScaling
        The parameters the axes start from (a preset, or physical data through
        :meth:`TrackParams.from_physical`; its PhysicalScaling adds speeds in m/s and km/h).
    axes : mapping
        Parameter name (``mu_s``, ``mu_b``, ``kappa_p``, ``kappa_b``, ``eta_s``, ``eta_N``,
        ``damping``, or ``kappa_c``, the contact spring of the moving mass) → strictly increasing
        1-D sequence of values; any number of axes.  See :func:`linear_axis`, :func:`log_axis`
        and :func:`table2_axis` (Table 2's ranges).
    damping : number or None
        ηp = ηb = ηf of every point (a ``damping`` axis overrides it); None keeps the base's.
    eta_M : number or sequence
        Mass ratios ηM for the mass CV and the interval count.
    quantities : sequence of str
        ``"force_cv"`` (lowest moving-force CV, exact route, its kind and branch), ``"mass_cv"``
        (mass CV for each ηM), ``"intervals"`` (number of unstable α-intervals in
        ``alpha_range`` for each ηM — traces the whole range, about 20× a mass CV).
    store : path, URL or Zarr store, optional
        Where the Dataset is written, chunk by chunk; rerunning the same call on it computes
        only the missing chunks.  A store made with other settings is refused.  None: in memory.
    client : distributed.Client or str, optional
        An existing cluster (a Client or its scheduler address).  None starts a LocalCluster of
        ``workers`` processes (default: the machine's cores), one thread each.
    digits : int
        Correct digits of every critical velocity.
    chunks : int, mapping or sequence, optional
        Points per task along each axis (default: about 20 s of work per chunk, see
        :func:`~trackstab_exact.parameter_atlas.plan.auto_chunks`; on a rerun the store's).
    progress : bool or None
        A progress bar (points) and a line saying how many chunks were already in the store; None:
        the session default (off in library calls, :mod:`trackstab_exact.progress`), and never
        into a file or pipe.
    alpha_range : (lo, hi)
        α-range searched by the mass CV and the interval count (default 0.05 … 5).
    workers : int, optional
        Size of the LocalCluster started when ``client`` is None.
    kappa_c : number, optional
        Stiffness κc = k_c χ/k_f of a contact spring between the moving mass and the rail, the
        same at every point (None: rigid contact), passed to the mass CV and the interval count;
        a ``kappa_c`` axis varies it instead (not both).  Stored in the attribute ``kappa_c``
        and as a scalar coordinate; needs ``mass_cv`` or ``intervals``.

    Returns
    -------
    xarray.Dataset
        Dimensions: the axes (and ``eta_M``); data variables listed by
        :func:`~trackstab_exact.parameter_atlas.layout.describe_variables` (``force_cv``, ``mass_cv``,
        ``status``, ``error`` …); provenance in ``attrs``.  Read from the store (values on
        access) or, with ``store=None``, in memory.

    Raises
    ------
    ValueError
        Bad input (unknown axis, empty axis, a value outside the physical domain, …) or a store
        made with other settings (:class:`~trackstab_exact.parameter_atlas.store.AtlasStoreError`);
        nothing is written then.
    AtlasIncompleteError
        Some chunks were lost (their workers died repeatedly); the others are stored.

    Notes
    -----
    A point that fails (any exception of the computation) gets the status ``failed`` and its
    error text; it never stops the atlas.  Killing a worker loses nothing: the scheduler
    reruns its chunks elsewhere.  Killing the caller loses at most the chunks in flight.

    Examples
    --------
    >>> import trackstab_exact as ts
    >>> ds = ts.atlas(ts.TrackParams.preset("case3"), {"kappa_b": [2, 3]}, damping=0,
    ...               quantities=("force_cv",), workers=1, progress=False)  # doctest: +SKIP
    >>> ds.force_cv.values  # doctest: +SKIP
    array([0.41..., 0.44...])
    """
    require_extra()
    plan = _make_plan(base, axes, damping, eta_M, quantities, digits, chunks, alpha_range, kappa_c)
    _check_client(client, workers)
    if client is None:  # a LocalCluster: its worker processes re-import the main script
        check_main_guarded()
    command = _command or _call_text(plan.base if not isinstance(base, TrackParams) else base, plan.axes,
                                     damping, plan.eta_M, plan.quantities, plan.digits, chunks, plan.alpha_range,
                                     plan.vehicle)
    cluster = ClusterSettings(client, workers, _resolve_progress(progress), _on_chunk)
    return _compute_atlas(plan, store, cluster, command, chunks_given=chunks is not None, damping=damping)


@dataclasses.dataclass
class ClusterSettings:
    """Where and how the chunks run: a client (None: a LocalCluster of ``workers`` processes), the
    progress bar, and a callback after each stored chunk (tests)."""

    client: object = None
    workers: int | None = None
    progress: bool = True
    on_chunk: object = None


@dataclasses.dataclass
class AtlasRun:
    """The record of one call on a store (one entry of the store's ``runs`` attribute)."""

    start: str
    command: str
    chunks_skipped: int = 0
    chunks_computed: int = 0
    chunks_lost: int = 0
    scheduler: str | None = None
    workers: int | None = None
    end: str | None = None
    #: (chunk id, exception) of every chunk whose workers kept dying; not stored
    lost: list = dataclasses.field(default_factory=list, repr=False)

    def record(self) -> dict:
        """The JSON-ready entry of the store's ``runs`` attribute."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "lost"}


def _compute_atlas(plan: AtlasPlan, store, cluster: ClusterSettings, command: str, *, chunks_given: bool,
                   damping):
    """Open (or create) the store, compute the chunks it lacks, record the run, return the Dataset."""
    t_start = _now()
    in_memory = store is None
    if in_memory:
        import zarr

        store = zarr.storage.MemoryStore()
    plan, done = _open_store(store, plan, chunks_given, damping, command, t_start)
    todo = [cid for cid in plan.chunk_ids() if cid not in done]
    if done and cluster.progress:
        _say(f"atlas: {len(done)} of {plan.n_chunks} chunks already in {store_label(store)} (skipped); "
             f"computing {len(todo)}")
    run = AtlasRun(start=t_start, command=command, chunks_skipped=len(done))
    try:
        if todo:
            with contextlib.ExitStack() as stack:
                _run_on_cluster(plan, store, todo, done, cluster, run, stack)
    finally:
        run.end = _now()
        _record_run(store, plan, run)
    if run.lost:
        cid, e = run.lost[0]
        raise AtlasIncompleteError(f"{len(run.lost)} of {plan.n_chunks} chunks could not be computed (first: chunk "
                                   f"{cid}: {type(e).__name__}: {e}); the others are in "
                                   f"{store_label(store)} — rerun the same call to compute the missing ones")
    ds = open_atlas(store)
    return ds.load() if in_memory else ds


def _make_plan(base, axes, damping, eta_M, quantities, digits, chunks, alpha_range, kappa_c=None) -> AtlasPlan:
    """Every argument checked (one-line ValueErrors, before anything is written) → the plan."""
    params, v_ref = _base(base)
    if damping is not None:
        params = params.with_damping(real_arg(damping, "damping", nonnegative=True))
    quantities = _quantities(quantities)
    etas = _eta_M(eta_M, quantities)
    digits = _digits(digits)
    lo, hi = real_range(alpha_range, "alpha_range", positive=True)
    ax = check_axes(params, axes)
    vehicle = _vehicle(kappa_c, ax, quantities)
    _check_damped(params, ax, quantities)
    shape = tuple(len(a.values) for a in ax)
    chunk_shape = _chunks(chunks, tuple(a.name for a in ax), shape, quantities, len(etas))
    return AtlasPlan(params, ax, etas, quantities, digits, (lo, hi), chunk_shape, v_ref, vehicle)


def _open_store(store, plan: AtlasPlan, chunks_given: bool, damping, command: str, t_start: str):
    """(plan, done chunk ids): a new store gets its template; an existing one must have been made
    with the same settings (its chunks are adopted when the call gave none)."""
    settings = {"trackstab_exact_version": _version(), **plan.settings()}
    stored = read_settings(store)
    if stored is None:
        create_store(store, plan, _attrs(plan, settings, damping, command, t_start))
        return plan, set()
    settings = check_settings(store, stored, settings, chunks_given=chunks_given)
    plan = dataclasses.replace(plan, chunk_shape=tuple(settings["chunks"]))
    return plan, done_chunks(store, plan)


def _version() -> str:
    from trackstab_exact.version import __version__

    return __version__


def _say(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def _attrs(plan: AtlasPlan, settings: dict, damping, command: str, t_start: str) -> dict:
    import dask
    import xarray
    import zarr

    method = "; ".join(_METHOD[q] for q in plan.quantities)
    if plan.has_contact_spring:
        method += "; " + _CONTACT_METHOD
    attrs = {
        "title": "trackstab_exact critical-velocity atlas",
        "trackstab_exact_version": _version(),
        "digits": plan.digits,
        "damping": "base" if damping is None else exact_text(to_fraction(damping)),
        "base_params": repr(plan.base),
        "eta_M": json.dumps(settings["eta_M"]),
        "alpha_range": json.dumps(settings["alpha_range"]),
        "quantities": json.dumps(list(plan.quantities)),
        "method": method + "; executor: dask.distributed, chunks of grid points, one thread per worker process",
        "v_ref_mps": math.nan if plan.v_ref is None else plan.v_ref,
        "status_meanings": " ".join(STATUS_NAMES),
        "start_time": t_start,
        "end_time": "",
        "command": command,
        "complete": False,
        "runs": "[]",
        "software": f"dask {dask.__version__}, xarray {xarray.__version__}, zarr {zarr.__version__}",
        SETTINGS_ATTR: json.dumps(settings),
    }
    attrs.update((name, exact_text(v)) for name, v in plan.vehicle)  # "kappa_c": "100"
    return attrs


def _record_run(store, plan: AtlasPlan, run: AtlasRun) -> None:
    import zarr

    g = zarr.open_group(store, mode="r")
    runs = json.loads(g.attrs.get("runs", "[]")) + [run.record()]
    complete = len(done_chunks(store, plan)) == plan.n_chunks
    update_attrs(store, {"runs": json.dumps(runs), "end_time": run.end, "complete": complete,
                         "last_run_chunks_computed": run.chunks_computed,
                         "last_run_chunks_skipped": run.chunks_skipped})


def _plan_value(plan: AtlasPlan) -> AtlasPlan:
    """The plan itself: the task whose result every chunk task reads (see :func:`_submit_chunks`)."""
    return plan


def _submit_chunks(client, plan: AtlasPlan, todo) -> tuple:
    """(plan future, chunk futures): one task per chunk, in ``todo``'s order (earlier ones first).

    The plan is sent once, as a task of its own that every chunk depends on, its result copied
    to every worker (so the chunks are spread over all of them from the start).  It is not
    scattered: scattered data whose every holder dies cannot be recovered, and dask cancels
    every chunk still to run (a one-worker cluster whose worker is killed and restarted by its
    nanny, or all the holders lost at once), whereas a lost task result is recomputed from its
    task.  The caller holds the plan future for the whole run, so the scheduler keeps the task."""
    token = f"{time.time_ns():x}"
    plan_f = client.submit(_plan_value, plan, key=f"atlas-{token}-plan", pure=False, priority=1)
    client.replicate([plan_f])  # on every worker, so the chunks are spread over all from the start
    chunks = [client.submit(compute_chunk, plan_f, cid, key=f"atlas-{token}-{'-'.join(map(str, cid))}",
                            priority=-order, pure=False) for order, cid in enumerate(todo)]
    return plan_f, chunks


def _run_on_cluster(plan, store, todo, done, settings: ClusterSettings, run: AtlasRun, stack) -> None:
    from distributed import as_completed
    from tqdm.auto import tqdm

    client, cluster, own = _connect(settings.client, settings.workers, stack)
    futures = []  # every future of the run, the plan's first: cancelled at the end
    bar = None
    try:
        _check_threads(client)
        run.scheduler = client.scheduler.address
        run.workers = len(client.nthreads())
        plan_f, chunk_futures = _submit_chunks(client, plan, todo)
        futures = [plan_f, *chunk_futures]
        done_pts = sum(math.prod(plan.region_shape(c)) for c in done)
        bar = tqdm(total=plan.n_points, initial=done_pts, unit="pt", desc="atlas", disable=not settings.progress,
                   dynamic_ncols=True)
        cid_of = {f.key: cid for f, cid in zip(chunk_futures, todo)}
        writer = ChunkWriter(store, plan)
        for fut in as_completed(chunk_futures):
            cid = cid_of[fut.key]
            try:
                res = fut.result()
            except Exception as e:  # the chunk's workers kept dying (KilledWorker) or the task broke
                run.lost.append((cid, e))
                run.chunks_lost += 1
                continue
            finally:
                fut.release()
            writer.write(res)
            run.chunks_computed += 1
            bar.update(math.prod(plan.region_shape(cid)))
            if settings.on_chunk is not None:
                settings.on_chunk(cid, client)
    finally:
        if bar is not None:
            bar.close()
        for f in futures:
            f.cancel()
        if own:
            client.close()
        if cluster is not None:
            cluster.close()
