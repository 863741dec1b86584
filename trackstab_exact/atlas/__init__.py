"""The critical-velocity atlas: sweeps over the admissible track space on dask.distributed, in Zarr.

One job per module:

* :mod:`~trackstab_exact.atlas.axes` — the axes a grid may have, linear/log/Table 2 helpers,
  validation of the user's axes;
* :mod:`~trackstab_exact.atlas.point` — what is computed at one grid point and its status;
* :mod:`~trackstab_exact.atlas.layout` — the Dataset's data variables (one table);
* :mod:`~trackstab_exact.atlas.plan` — the grid, its chunks (the tasks) and the worker's task;
* :mod:`~trackstab_exact.atlas.store` — the Zarr store: template, region writes, resumption;
* :mod:`~trackstab_exact.atlas.run` — :func:`atlas`, which ties them to a dask cluster.

Only :mod:`~trackstab_exact.atlas.run` and :mod:`~trackstab_exact.atlas.store` need the
``atlas`` extra (dask.distributed, xarray, zarr), and they import it when called.

Note: ``trackstab_exact.atlas`` (the package top's name) is the function :func:`atlas`; the
other names of this subpackage are imported with ``from trackstab_exact.atlas import ...``.
"""

from trackstab_exact.atlas.axes import AXIS_NAMES, linear_axis, log_axis, table2_axis
from trackstab_exact.atlas.layout import describe_variables
from trackstab_exact.atlas.point import QUANTITIES, STATUS_NAMES
from trackstab_exact.atlas.run import AtlasIncompleteError, atlas
from trackstab_exact.atlas.store import AtlasStoreError, open_atlas

__all__ = ["atlas", "linear_axis", "log_axis", "table2_axis", "open_atlas", "describe_variables",
           "AtlasStoreError", "AtlasIncompleteError", "AXIS_NAMES", "QUANTITIES", "STATUS_NAMES"]
