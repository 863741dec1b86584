"""Running pure work items: in this process ("serial"), or on any ``concurrent.futures``-style
executor (a dask.distributed ``Client.get_executor()`` works the same way: only ``submit`` and ``concurrent.futures.as_completed`` are used).  Use
processes, not threads: python-flint's working precision is process-global."""

from __future__ import annotations

__all__ = ["run_jobs", "shutdown_pool"]


def shutdown_pool(pool):
    """Shut down an executor this package made (nothing for None or "serial"); work started
    ahead and not begun is cancelled."""
    if hasattr(pool, "shutdown"):
        pool.shutdown(cancel_futures=True)


def run_jobs(fn, items, executor, progress, desc):
    """Map ``fn`` over ``items``: here (``executor`` None or "serial") or on an Executor (the
    caller owns it), with a tqdm bar when ``progress``; results in the order of ``items``."""
    items = list(items)
    if not items:
        return []
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(items), desc=desc, leave=False)
    out = [None] * len(items)
    try:
        if executor is None or executor == "serial":
            for i, it in enumerate(items):
                out[i] = fn(it)
                if bar:
                    bar.update(1)
            return out
        import concurrent.futures as cf
        futs = {executor.submit(fn, it): i for i, it in enumerate(items)}
        for f in cf.as_completed(futs):
            out[futs[f]] = f.result()
            if bar:
                bar.update(1)
        return out
    finally:
        if bar:
            bar.close()
