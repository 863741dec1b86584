"""The critical-velocity atlas: sweeps over the admissible track space on dask.distributed, in Zarr.

One job per module:

* :mod:`~trackstab_exact.parameter_atlas.axes` — the axes a grid may have, linear/log/Table 2 helpers,
  validation of the user's axes;
* :mod:`~trackstab_exact.parameter_atlas.point` — what is computed at one grid point and its status;
* :mod:`~trackstab_exact.parameter_atlas.layout` — the Dataset's data variables (one table);
* :mod:`~trackstab_exact.parameter_atlas.plan` — the grid, its chunks (the tasks) and the worker's task;
* :mod:`~trackstab_exact.parameter_atlas.store` — the Zarr store: template, region writes, resumption;
* :mod:`~trackstab_exact.parameter_atlas.run` — :func:`atlas`, which ties them to a dask cluster.

Only :mod:`~trackstab_exact.parameter_atlas.run` and :mod:`~trackstab_exact.parameter_atlas.store` need the
``atlas`` extra (dask.distributed, xarray, zarr), and they import it when called.

The package is named ``parameter_atlas`` so that no function shadows it: ``trackstab_exact.atlas``
(the package top's name) is the function :func:`atlas`; the other names of this subpackage are
imported with ``from trackstab_exact.parameter_atlas import ...``.
"""

from trackstab_exact.parameter_atlas.axes import AXIS_NAMES, linear_axis, log_axis, table2_axis
from trackstab_exact.parameter_atlas.layout import describe_variables
from trackstab_exact.parameter_atlas.point import QUANTITIES, STATUS_NAMES
from trackstab_exact.parameter_atlas.run import AtlasIncompleteError, atlas
from trackstab_exact.parameter_atlas.store import AtlasStoreError, open_atlas

__all__ = ["atlas", "linear_axis", "log_axis", "table2_axis", "open_atlas", "describe_variables",
           "AtlasStoreError", "AtlasIncompleteError", "AXIS_NAMES", "QUANTITIES", "STATUS_NAMES"]
