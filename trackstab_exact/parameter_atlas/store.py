"""The atlas on disk: an xarray Dataset in a Zarr store, written one chunk at a time.

Layout.  Zarr format 2 with consolidated metadata (read by every Zarr implementation and by a
plain ``xarray.open_zarr(path)``); one Zarr chunk per atlas chunk (task), so every region write
covers whole Zarr chunks.  Coordinates: one per axis (float64, the exact values as strings in
the attribute ``exact_values``; a vehicle axis such as ``kappa_c`` also has a ``description``),
``eta_M``, and a scalar coordinate for a fixed vehicle keyword (``kappa_c`` of ``atlas(...,
kappa_c=...)``, also in the attribute ``kappa_c``).  The settings that determine every number are
kept as JSON in the attribute ``trackstab_atlas_settings``.

Lossless resumption.  The template (metadata only, no chunk data) is written first.  A finished
chunk is written by two region writes: every data variable except ``status``, then ``status``.
A chunk counts as done when every point of its ``status`` holds a status code other than 0
(``not_computed``), so a writer killed between the two writes leaves the chunk to be recomputed,
never half-counted.  The ``status`` chunks carry a CRC-32 checksum (numcodecs' ``crc32``
filter, which zarr-python, and so ``xarray.open_zarr``, reads), so a status chunk whose file
was cut short — possible on a store that does not write each file whole, unlike Zarr's local
store (a temporary file, then a rename) or an object store — fails its check and counts as not
done, instead of decoding to arbitrary bytes; a rerun computes and writes that chunk again.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from trackstab_exact.parameter_atlas.axes import SYMBOLS, VEHICLE_AXES, VEHICLE_DESCRIPTIONS
from trackstab_exact.parameter_atlas.plan import AtlasPlan, ChunkResult
from trackstab_exact.parameter_atlas.point import NOT_COMPUTED, STATUS_NAMES
from trackstab_exact.errors import AtlasStoreError

__all__ = ["AtlasStoreError", "SETTINGS_ATTR", "read_settings", "check_settings", "differing_parts", "create_store",
           "done_chunks", "ChunkWriter", "update_attrs", "open_atlas", "store_label"]

SETTINGS_ATTR = "trackstab_atlas_settings"
ZARR_FORMAT = 2



def store_label(store) -> str:
    return str(store) if isinstance(store, (str, os.PathLike)) else type(store).__name__


def _local_path(store):
    return Path(store) if isinstance(store, (str, os.PathLike)) and "://" not in str(store) else None


def read_settings(store) -> dict | None:
    """The stored settings, or None when there is no store there yet.

    Raises :class:`AtlasStoreError` when something that is not an atlas store is there.
    """
    import zarr

    path = _local_path(store)
    if path is not None and not path.exists():
        return None
    try:
        g = zarr.open_group(store, mode="r")
    except (FileNotFoundError, zarr.errors.GroupNotFoundError, zarr.errors.NodeTypeValidationError,
            zarr.errors.ContainsArrayError):
        if path is not None and (path.is_file() or any(path.iterdir())):
            raise AtlasStoreError(f"{store_label(store)} exists and is not a Zarr group; choose another "
                                  "store path") from None
        return None
    text = g.attrs.get(SETTINGS_ATTR)
    if text is None:
        if path is not None and not any(p.name not in (".zgroup", ".zattrs", "zarr.json", ".zmetadata")
                                        for p in path.iterdir()):
            return None  # an empty group (a creation that stopped before the template)
        raise AtlasStoreError(f"{store_label(store)} is a Zarr store but not an atlas store (no "
                              f"{SETTINGS_ATTR} attribute); choose another store path")
    return json.loads(text)


def check_settings(store, stored: dict, wanted: dict, *, chunks_given: bool) -> dict:
    """Refuse a store made with other settings; returns the settings to use (``chunks`` of the
    store when the call did not give any)."""
    wanted = dict(wanted)
    if not chunks_given and "chunks" in stored:
        wanted["chunks"] = stored["chunks"]
    diff = [k for k in sorted(set(stored) | set(wanted)) if stored.get(k) != wanted.get(k)]
    if diff:
        what = "; ".join("{}: {} in the store, {} now".format(
            k, *differing_parts(json.dumps(stored.get(k), ensure_ascii=False),
                                json.dumps(wanted.get(k), ensure_ascii=False))) for k in diff)
        raise AtlasStoreError(f"{store_label(store)} was made with other settings ({what}); use another "
                              "store, or delete it to start afresh")
    return wanted


def differing_parts(a: str, b: str, width: int = 60, before: int = 20) -> tuple:
    """``a`` and ``b`` cut to at most ``width`` characters from shortly before where they first
    differ (``before`` characters of common context, back to the start of that ", "-separated
    item), elisions marked "...".

    >>> differing_parts("TrackParams(mu_s=3, " + "x" * 80 + ", eta_p=1e-4)", "TrackParams(mu_s=3, " + "x" * 80 + ", eta_p=1e-6)")
    ('...eta_p=1e-4)', '...eta_p=1e-6)')
    """
    i = next((k for k, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
    start = 0
    if max(len(a), len(b)) > width:
        start = max(0, i - before)
        item = a.rfind(", ", max(0, i - 2 * before), i)
        if item >= 0:
            start = item + 2

    def cut(s):
        part = s[start:start + width]
        return ("..." if start else "") + part + ("..." if start + width < len(s) else "")
    return cut(a), cut(b)


def _coords(plan: AtlasPlan) -> dict:
    coords = {}
    for a in plan.axes:
        attrs = {"long_name": SYMBOLS[a.name], "exact_values": a.exact_strings(), "spacing": a.spacing,
                 "units": "1"}
        if a.name in VEHICLE_AXES:
            attrs["description"] = VEHICLE_DESCRIPTIONS[a.name]
        coords[a.name] = (a.name, np.array([float(v) for v in a.values]), attrs)
    for name, value in plan.vehicle:
        coords[name] = ((), np.float64(value), {"long_name": SYMBOLS[name], "units": "1",
                                                "exact_values": [plan.settings()[name]],
                                                "description": VEHICLE_DESCRIPTIONS[name]})
    if plan.eta_M:
        coords["eta_M"] = ("eta_M", np.array([float(e) for e in plan.eta_M]),
                           {"long_name": "mass ratio ηM = Mχ/m", "units": "1",
                            "exact_values": plan.settings()["eta_M"]})
    return coords


def create_store(store, plan: AtlasPlan, attrs: dict) -> None:
    """Write the template: coordinates, empty (lazy) data variables, attributes."""
    import dask.array as da
    import numcodecs
    import xarray as xr

    dims = plan.dims
    data = {}
    encoding = {}
    for v in plan.variables:
        shape = plan.shape + ((len(plan.eta_M),) if v.per_eta else ())
        chunks = plan.chunk_shape + ((len(plan.eta_M),) if v.per_eta else ())
        arr = da.full(shape, v.fill, dtype=v.dtype, chunks=chunks)
        data[v.name] = (dims + (("eta_M",) if v.per_eta else ()), arr, v.attrs())
        encoding[v.name] = {"chunks": chunks}
    encoding["status"]["filters"] = [numcodecs.CRC32()]  # the commit mark checks itself (done_chunks)
    ds = xr.Dataset(data, coords=_coords(plan), attrs=attrs)
    ds.to_zarr(store, mode="w", compute=False, zarr_format=ZARR_FORMAT, consolidated=True,
               encoding=encoding)


def done_chunks(store, plan: AtlasPlan) -> set:
    """The chunk ids whose every point has a status (written completely).

    A status chunk that cannot be read back (its checksum or its decompression fails: a write
    cut short) or that holds a value that is no status code counts as not done."""
    import zarr

    status = zarr.open_group(store, mode="r")["status"]
    try:
        whole = np.asarray(status[...])
    except RuntimeError:  # numcodecs' error for a chunk that fails its check: read chunk by chunk
        whole = None
    done = set()
    for cid in plan.chunk_ids():
        region = plan.region(cid)
        codes = whole[region] if whole is not None else _readable_status(status, region)
        if codes is not None and np.all((codes > NOT_COMPUTED) & (codes < len(STATUS_NAMES))):
            done.add(cid)
    return done


def _readable_status(status, region):
    """The stored status codes of one chunk, or None when its chunk cannot be decoded."""
    try:
        return np.asarray(status[region])
    except RuntimeError:
        return None


class ChunkWriter:
    """Region writes of finished chunks into an open store (the arrays are opened once).

    Each chunk is written as every data variable except ``status``, then ``status`` (the
    commit mark).  The values are stored as xarray encodes them (floats with NaN as fill,
    integers and booleans raw, text as vlen-utf8), so ``xarray.open_zarr`` reads them back.
    """

    def __init__(self, store, plan: AtlasPlan):
        import zarr

        g = zarr.open_group(store, mode="r+", zarr_format=ZARR_FORMAT, use_consolidated=False)
        self.plan = plan
        self.arrays = {v.name: g[v.name] for v in plan.variables}

    def write(self, result: ChunkResult) -> None:
        region = self.plan.region(result.cid)
        for name, a in result.arrays.items():
            if name != "status":
                self.arrays[name][region] = a
        self.arrays["status"][region] = result.arrays["status"]


def update_attrs(store, changes: dict) -> None:
    """Set attributes of the store's root group and re-consolidate its metadata."""
    import zarr

    g = zarr.open_group(store, mode="r+", zarr_format=ZARR_FORMAT, use_consolidated=False)
    g.attrs.update(changes)
    zarr.consolidate_metadata(store, zarr_format=ZARR_FORMAT)


def open_atlas(store):
    """Open an atlas store as an :class:`xarray.Dataset` (values read on access, no dask).

    The same as ``xarray.open_zarr(store, chunks=None)``; ``xarray.open_zarr(store)`` works too
    (dask-backed arrays).
    """
    import xarray as xr

    return xr.open_zarr(store, chunks=None)
