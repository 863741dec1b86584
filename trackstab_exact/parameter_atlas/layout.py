"""The atlas Dataset's data variables: names, dimensions, types, fill values and attributes.

One table (:data:`VARIABLES`) is the single source of truth: the worker fills arrays from it,
the store creates its template from it, the docs list it (``describe_variables()``).
Dimensions: ``G`` = the grid axes in the order given; ``G+eta_M`` adds the mass-ratio axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trackstab_exact.parameter_atlas.point import STATUS_NAMES

__all__ = ["Var", "VARIABLES", "STR", "variables_for", "describe_variables", "status_attrs"]

#: numpy's object dtype tagged as variable-length UTF-8 text (xarray's vlen-str convention), so
#: string variables stay lazy in the template and are stored as Zarr vlen-utf8 arrays.
STR = np.dtype("O", metadata={"element_type": str})


@dataclass(frozen=True)
class Var:
    name: str
    needs: str          # "always", a quantity name, or "physical:<quantity>"
    per_eta: bool       # has the eta_M dimension
    dtype: object
    fill: object
    long_name: str
    units: str = ""

    def attrs(self) -> dict:
        a = {"long_name": self.long_name}
        if self.units:
            a["units"] = self.units
        if self.name.endswith("status"):
            a.update(status_attrs())
        return a


def status_attrs() -> dict:
    """CF flag attributes of the status variables."""
    return {"flag_values": list(range(len(STATUS_NAMES))), "flag_meanings": " ".join(STATUS_NAMES)}


_NAN = math.nan
VARIABLES = (
    Var("status", "always", False, np.int8, 0, "overall status of the point (largest code of its answers)"),
    Var("error", "always", False, STR, "", "error text of every failed answer at the point (empty if none)"),
    Var("compute_seconds", "always", False, np.float64, _NAN, "wall time spent on the point by its worker", "s"),
    Var("cpu_seconds", "always", False, np.float64, _NAN,
        "CPU time of the worker process on the point (below compute_seconds: the core was shared)", "s"),
    Var("force_cv", "force_cv", False, np.float64, _NAN,
        "lowest critical velocity ratio α = v/v_ref of a moving force (exact route, Sec. 3.3)", "1"),
    Var("force_cv_err", "force_cv", False, np.float64, _NAN, "certified bound on |true − force_cv|", "1"),
    Var("force_cv_p", "force_cv", False, np.float64, _NAN, "wavenumber p of the resonance", "1"),
    Var("force_cv_branch", "force_cv", False, np.int8, 0, "dispersion branch k of the lowest CV (CVk; 0: none)"),
    Var("force_cv_label", "force_cv", False, STR, "", "the paper's label of the lowest CV (CV1, CV2, CV3)"),
    Var("force_resonances", "force_cv", False, np.int8, 0, "number of moving-force resonances (1, 3 or 5)"),
    Var("force_cv_status", "force_cv", False, np.int8, 0, "status of the force CV"),
    Var("mass_cv", "mass_cv", True, np.float64, _NAN,
        "critical velocity ratio α of a moving mass ηM: the lowest unstable α (Sec. 3.2)", "1"),
    Var("mass_cv_err", "mass_cv", True, np.float64, _NAN, "proven bound on |true − mass_cv| (alpha_err)", "1"),
    Var("mass_cv_q", "mass_cv", True, np.float64, _NAN, "real mass-induced frequency q at the limit", "1"),
    Var("mass_cv_N", "mass_cv", True, np.int8, -1, "unstable mass-induced frequencies just above mass_cv"),
    Var("mass_cv_guarantee", "mass_cv", True, STR, "", "what the result says was certified about the crossing"),
    Var("mass_cv_completeness", "mass_cv", True, STR, "",
        "how the result says the absence of instability below mass_cv was established"),
    Var("mass_cv_status", "mass_cv", True, np.int8, 0, "status of the mass CV"),
    Var("n_intervals", "intervals", True, np.int16, -1,
        "number of unstable α-intervals in the searched α-range (-1: not computed)"),
    Var("n_intervals_checked", "intervals", True, np.bool_, False,
        "the count in every interval was confirmed by the argument principle"),
    Var("intervals_status", "intervals", True, np.int8, 0, "status of the interval count"),
    Var("force_cv_mps", "physical:force_cv", False, np.float64, _NAN, "force CV as a speed", "m/s"),
    Var("force_cv_kmh", "physical:force_cv", False, np.float64, _NAN, "force CV as a speed", "km/h"),
    Var("mass_cv_mps", "physical:mass_cv", True, np.float64, _NAN, "mass CV as a speed", "m/s"),
    Var("mass_cv_kmh", "physical:mass_cv", True, np.float64, _NAN, "mass CV as a speed", "km/h"),
)


def variables_for(quantities: tuple, physical: bool) -> tuple:
    """The variables an atlas of these quantities has (``physical``: the base had units)."""
    out = []
    for v in VARIABLES:
        if v.needs == "always" or v.needs in quantities:
            out.append(v)
        elif v.needs.startswith("physical:") and physical and v.needs.split(":", 1)[1] in quantities:
            out.append(v)
    return tuple(out)


def describe_variables() -> str:
    """A plain-text list of every data variable (name, dimensions, meaning, units)."""
    rows = []
    for v in VARIABLES:
        dims = "G+eta_M" if v.per_eta else "G"
        needs = "" if v.needs == "always" else f" [{v.needs}]"
        rows.append(f"{v.name:20s} {dims:8s} {v.long_name}{' (' + v.units + ')' if v.units else ''}{needs}")
    return "\n".join(rows)
