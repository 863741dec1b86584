"""Plots (matplotlib).  Numerics never import this package; it imports the numerics' results.

One submodule per topic; their public functions are re-exported here.
"""

import matplotlib

__all__: list[str] = []

# --- re-exports: one line per topic module (keep this block sorted) ---
from trackstab_exact.plotting.resonance import plot_dispersion  # noqa: E402,I001
__all__ += ["plot_dispersion"]
from trackstab_exact.plotting.flexibility import plot_flexibility  # noqa: E402,I001
__all__ += ["plot_flexibility"]
from trackstab_exact.plotting.green import plot_d_decomposition, plot_green_kernel, plot_green_series  # noqa: E402,I001
__all__ += ["plot_d_decomposition", "plot_green_series", "plot_green_kernel"]
from trackstab_exact.plotting.instability import (branch_description, damping_label,  # noqa: E402,I001
                                                  plot_instability_lines, plot_qm)
__all__ += ["plot_instability_lines", "plot_qm", "branch_description", "damping_label"]
from trackstab_exact.plotting.stability import plot_stability  # noqa: E402,I001
__all__ += ["plot_stability"]
from trackstab_exact.plotting.steady import (plot_finite_beam_growth, plot_finite_beam_response,  # noqa: E402,I001
                                             plot_parametric, plot_parametric_family)
__all__ += ["plot_parametric", "plot_parametric_family", "plot_finite_beam_response", "plot_finite_beam_growth"]
from trackstab_exact.plotting.atlas import plot_atlas  # noqa: E402,I001
__all__ += ["plot_atlas"]
# --- end re-exports ---
