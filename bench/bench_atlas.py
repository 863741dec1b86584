"""Benchmark of the critical-velocity atlas (trackstab_exact.parameter_atlas) on dask.distributed.

* Force CV: points per second per worker (serial, in this process) and a 2,000-point atlas
  over (κp, κb) — Table 2's whole ranges, base Case 3 — on a 2-worker LocalCluster.
* Mass CV at damping 1e-4, ηM = 60 (base Case 3, κp and κb around it): the same 16 points
  serially, on a plain 2-process pool (no dask: what the machine allows) and on 2 dask workers
  (speed-up), then a 210-point atlas end to end; and 4 tracks × 8 contact springs κc serially
  at damping 1e-4 and 1e-6 (a track's slice scans serve all its springs).
* The dask overhead per chunk (1-point force-CV chunks: wall × workers − compute, per chunk)
  and the client's Zarr write per chunk.
* The estimated time of a 10⁶-point 5-D atlas on 100 workers from the measured per-point costs.

"CPU share" is CPU time / wall time of the computing processes: below 1 the cores were shared
with other work on the machine, which lowers every speed-up measured here.

Run alone with ``.venv/bin/python bench/run.py atlas`` (about 15 minutes on 2 cores).  Numbers
are wall-clock on whatever else the machine is doing: the load average is printed with them.
"""

from __future__ import annotations

import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np

import trackstab_exact as ts
from trackstab_exact.parameter_atlas import log_axis
from trackstab_exact.parameter_atlas.axes import check_axes
from trackstab_exact.parameter_atlas.plan import AtlasPlan, auto_chunks, compute_chunk
from trackstab_exact.parameter_atlas.store import ChunkWriter, create_store

WORKERS = 2
BASE = ts.TrackParams.preset("case3")
FORCE_AXES = {"kappa_p": log_axis("0.03", 42000, 50), "kappa_b": log_axis("0.04", 6000, 40)}  # 2,000 points
MASS_SPEEDUP_AXES = {"kappa_p": log_axis("0.02", "0.05", 4), "kappa_b": log_axis(2, 4, 4)}  # 16 points
MASS_AXES = {"kappa_p": log_axis("0.01", "0.3", 15), "kappa_b": log_axis(1, 10, 14)}  # 210 points
# 4 tracks × 8 contact springs (the springs innermost: a track's scans serve its springs)
SPRING_AXES = {"kappa_p": log_axis("0.02", "0.05", 2), "kappa_b": log_axis(2, 4, 2),
               "kappa_c": log_axis(100, 10000, 8)}
DAMPING, ETA_M = "1e-4", (60,)


def _load() -> str:
    try:
        return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:  # pragma: no cover
        return "load average n/a"


def _serial(axes, quantities, eta_M=(), damping=None) -> tuple[float, int, float]:
    """(wall seconds, points, CPU share) computing every point here, as one worker would."""
    from fractions import Fraction

    P = BASE.with_damping(damping) if damping is not None else BASE
    ax = check_axes(P, axes)
    shape = tuple(len(a.values) for a in ax)
    ts.clear_caches()  # as a fresh worker: no scans of an earlier row's tracks
    plan = AtlasPlan(P, ax, tuple(Fraction(e) for e in eta_M), quantities, 12, (Fraction(1, 20), Fraction(5)), shape)
    t0, c0 = time.perf_counter(), time.process_time()
    compute_chunk(plan, (0,) * len(shape))
    wall = time.perf_counter() - t0
    return wall, plan.n_points, (time.process_time() - c0) / wall


def _pool(axes, quantities, eta_M=(), damping=None) -> float:
    """Wall seconds of the same points on a plain 2-process pool (no dask): the machine's ceiling.

    The processes are spawned (not forked): a fork would inherit this process' caches, warm from
    the serial run of the same points, and look faster than any fresh worker."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    from fractions import Fraction

    P = BASE.with_damping(damping) if damping is not None else BASE
    ax = check_axes(P, axes)
    plan = AtlasPlan(P, ax, tuple(Fraction(e) for e in eta_M), quantities, 12, (Fraction(1, 20), Fraction(5)),
                     (1,) * len(ax))
    with ProcessPoolExecutor(WORKERS, mp_context=multiprocessing.get_context("spawn")) as ex:
        list(ex.map(abs, range(WORKERS)))  # workers started before the clock
        t0 = time.perf_counter()
        list(ex.map(compute_chunk, [plan] * plan.n_chunks, plan.chunk_ids()))
        return time.perf_counter() - t0


def _cpu_share(ds) -> str:
    """CPU time / wall time of the workers on their points (1.00: each had a whole core)."""
    return f"{float(ds.cpu_seconds.sum()) / float(ds.compute_seconds.sum()):.2f}"


def _timed_atlas(client, axes, quantities, store, **kw):
    t0 = time.perf_counter()
    ds = ts.atlas(BASE, axes, damping=kw.pop("damping", 0), quantities=quantities, store=store, client=client,
                  progress=False, **kw)
    wall = time.perf_counter() - t0
    return wall, ds


def _write_cost(tmp: Path) -> float:
    """Client-side seconds per chunk write (two region writes), 1-point force-CV chunks."""
    from fractions import Fraction

    ax = check_axes(BASE, {"kappa_b": [Fraction(k, 10) for k in range(1, 41)]})
    plan = AtlasPlan(BASE, ax, (), ("force_cv",), 12, (Fraction(1, 20), Fraction(5)), (1,))
    store = tmp / "w.zarr"
    create_store(store, plan, {"trackstab_atlas_settings": "{}"})
    results = [compute_chunk(plan, cid) for cid in plan.chunk_ids()]
    t0 = time.perf_counter()
    writer = ChunkWriter(store, plan)
    for r in results:
        writer.write(r)
    return (time.perf_counter() - t0) / len(results)


def run():
    from distributed import Client, LocalCluster

    tmp = Path(tempfile.mkdtemp(prefix="bench_atlas_"))
    rows_tp, rows_atlas, rows_over = [], [], []
    load0 = _load()

    # force CV, serial (one worker's throughput)
    t_ser, n_ser, cpu_ser = _serial({"kappa_p": log_axis("0.03", 42000, 20), "kappa_b": log_axis("0.04", 6000, 15)},
                           ("force_cv",))
    force_cost = t_ser / n_ser
    rows_tp.append({"quantity": "force CV (12 digits)", "mode": "serial, 1 process", "points": n_ser,
                    "wall [s]": f"{t_ser:.2f}", "points/s": f"{n_ser / t_ser:.0f}",
                    "s/point": f"{force_cost * 1e3:.2f} ms", "CPU share": f"{cpu_ser:.2f}", "speed-up": "1"})

    # mass CV, serial
    t_mser, n_mser, cpu_mser = _serial(MASS_SPEEDUP_AXES, ("mass_cv",), ETA_M, DAMPING)
    rows_tp.append({"quantity": "mass CV (1e-4, ηM=60)", "mode": "serial, 1 process", "points": n_mser,
                    "wall [s]": f"{t_mser:.1f}", "points/s": f"{n_mser / t_mser:.3f}",
                    "s/point": f"{t_mser / n_mser:.2f}", "CPU share": f"{cpu_mser:.2f}", "speed-up": "1"})

    spring_cost = {}
    for damping in (DAMPING, "1e-6"):
        t_sp, n_sp, cpu_sp = _serial(SPRING_AXES, ("mass_cv",), ETA_M, damping)
        spring_cost[damping] = t_sp * cpu_sp / n_sp
        rows_tp.append({"quantity": f"mass CV ({damping}, ηM=60), 4 tracks × 8 springs κc",
                        "mode": "serial, 1 process", "points": n_sp, "wall [s]": f"{t_sp:.1f}",
                        "points/s": f"{n_sp / t_sp:.3f}", "s/point": f"{t_sp / n_sp:.2f}",
                        "CPU share": f"{cpu_sp:.2f}", "speed-up": "1"})

    t_pool = _pool(MASS_SPEEDUP_AXES, ("mass_cv",), ETA_M, DAMPING)
    rows_tp.append({"quantity": "mass CV (1e-4, ηM=60)", "mode": f"plain process pool, {WORKERS} (no dask)",
                    "points": n_mser, "wall [s]": f"{t_pool:.1f}", "points/s": f"{n_mser / t_pool:.3f}",
                    "s/point": "", "CPU share": "", "speed-up": f"{t_mser / t_pool:.2f}"})

    import dask

    from trackstab_exact.parameter_atlas.run import WORKER_CONFIG

    t0 = time.perf_counter()
    config = dask.config.set(WORKER_CONFIG)  # as the atlas sets up its own LocalCluster
    cluster = LocalCluster(n_workers=WORKERS, threads_per_worker=1, processes=True, dashboard_address=":0",
                           silence_logs=40)
    client = Client(cluster)
    t_start = time.perf_counter() - t0
    try:
        # mass CV on 2 workers, same points
        wall, ds = _timed_atlas(client, MASS_SPEEDUP_AXES, ("mass_cv",), tmp / "ms.zarr", damping=DAMPING,
                                eta_M=ETA_M, chunks=1)
        rows_tp.append({"quantity": "mass CV (1e-4, ηM=60)", "mode": f"atlas, {WORKERS} workers", "points": n_mser,
                        "wall [s]": f"{wall:.1f}", "points/s": f"{n_mser / wall:.3f}",
                        "s/point": f"{float(ds.compute_seconds.mean()):.2f} (per worker)",
                        "CPU share": _cpu_share(ds), "speed-up": f"{t_mser / wall:.2f}"})

        # 2,000-point force-CV atlas
        wall, ds = _timed_atlas(client, FORCE_AXES, ("force_cv",), tmp / "f.zarr")
        ds_force = ds
        comp = float(ds.compute_seconds.sum())
        n = int(ds.status.size)
        rows_tp.append({"quantity": "force CV (12 digits)", "mode": f"atlas, {WORKERS} workers", "points": n,
                        "wall [s]": f"{wall:.2f}", "points/s": f"{n / wall:.0f}",
                        "s/point": f"{comp / n * 1e3:.2f} ms (per worker)",
                        "CPU share": _cpu_share(ds), "speed-up": f"{n / wall * force_cost:.2f}"})
        rows_atlas.append(_atlas_row("force CV over (κp, κb), Table 2 ranges", ds, wall, t_start))

        # dask overhead per chunk: 1-point chunks
        ax = {"kappa_b": [str(k / 10) for k in range(1, 201)]}
        wall1, ds1 = _timed_atlas(client, ax, ("force_cv",), tmp / "o.zarr", chunks=1)
        n1 = int(ds1.status.size)
        comp1 = float(ds1.compute_seconds.sum())
        over = (wall1 * WORKERS - comp1) / n1
        write = _write_cost(tmp)
        rows_over.append({"measure": "dask + store overhead per chunk (200 one-point chunks, 2 workers)",
                          "value": f"{over * 1e3:.1f} ms of worker time"})
        rows_over.append({"measure": "client-side Zarr write per chunk (data, then status)",
                          "value": f"{write * 1e3:.1f} ms"})
        rows_over.append({"measure": "LocalCluster start (2 workers)", "value": f"{t_start:.1f} s"})

        # ≥ 200-point mass-CV atlas at damping 1e-4
        wall, ds = _timed_atlas(client, MASS_AXES, ("force_cv", "mass_cv"), tmp / "m.zarr", damping=DAMPING,
                                eta_M=ETA_M)
        rows_atlas.append(_atlas_row("force + mass CV (1e-4, ηM=60) over (κp, κb) near Case 3", ds, wall, t_start))
        mass_cost = float(ds.compute_seconds.sum()) / int(ds.status.size)
        mass_cpu = float(ds.cpu_seconds.sum()) / int(ds.status.size)
        force_cpu = float(ds_force.cpu_seconds.sum()) / int(ds_force.status.size)
        force_wall = float(ds_force.compute_seconds.sum()) / int(ds_force.status.size)
    finally:
        client.close()
        cluster.close()
        config.__exit__(None, None, None)

    est = []
    N, W = 10**6, 100
    for label, c_wall, c_cpu, q in (("force CV", force_wall, force_cpu, ("force_cv",)),
                                    ("force + mass CV, one ηM", mass_cost, mass_cpu, ("force_cv", "mass_cv"))):
        per_chunk = math.prod(auto_chunks((16,) * 5, q, 1))
        chunks = math.ceil(N / per_chunk)
        client_writes = chunks * write
        row = {"atlas": f"10⁶ points, 5-D (16⁵), {label}", "workers": W, "auto chunk": f"{per_chunk} points",
               "s/point here (wall)": f"{c_wall:.4f}", "s/point (CPU)": f"{c_cpu:.4f}",
               "client writes (serial)": _hms(client_writes)}
        for tag, c in (("dedicated cores (CPU cost)", c_cpu), ("cores shared as here (wall cost)", c_wall)):
            row[f"estimate, {tag}"] = _hms(max(N * c / W, client_writes) + chunks * over / W)
        est.append(row)
    # κc the fifth axis (16 values): a chunk is a track with its springs; the cost a point measured
    # with 8 springs a track (an upper estimate: 16 springs share a track's scans among more points)
    c = spring_cost[DAMPING]
    per_chunk = math.prod(auto_chunks((16,) * 5, ("mass_cv",), 1, (4,)))
    chunks = math.ceil(N / per_chunk)
    client_writes = chunks * write
    est.append({"atlas": "10⁶ points, 5-D (16⁴ tracks × 16 springs κc), mass CV, one ηM", "workers": W,
                "auto chunk": f"{per_chunk} points", "s/point (CPU)": f"{c:.4f}",
                "client writes (serial)": _hms(client_writes),
                "estimate, dedicated cores (CPU cost)": _hms(max(N * c / W, client_writes) + chunks * over / W)})
    return [
        (f"Atlas throughput, serial vs {WORKERS} workers ({load0})", rows_tp),
        (f"Atlases end to end on a {WORKERS}-worker LocalCluster ({_load()})", rows_atlas),
        ("Atlas overheads", rows_over),
        ("Estimated time of a 10⁶-point atlas on 100 workers (from the measured per-point costs)", est),
    ]


def _atlas_row(what, ds, wall, t_start) -> dict:
    st = np.asarray(ds.status.values).ravel()
    from trackstab_exact.parameter_atlas import STATUS_NAMES

    counts = ", ".join(f"{STATUS_NAMES[c]} {int((st == c).sum())}" for c in sorted(set(st.tolist())))
    n = st.size
    comp = float(ds.compute_seconds.sum())
    return {"atlas": what, "points": n, "chunks": ds.attrs["last_run_chunks_computed"],
            "wall [s]": f"{wall:.1f}", "+ cluster start [s]": f"{t_start:.1f}",
            "Σ compute [s]": f"{comp:.1f}", "parallel efficiency": f"{comp / (wall * WORKERS):.2f}",
            "CPU share": _cpu_share(ds),
            "statuses": counts}


def _hms(s: float) -> str:
    if s < 120:
        return f"{s:.0f} s"
    if s < 7200:
        return f"{s / 60:.1f} min"
    return f"{s / 3600:.1f} h"
