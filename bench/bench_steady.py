"""Timings of the steady-state and finite-beam tools.

Rows: steady_deflection per ξ point (float, batched through residue_integral), precision mode
per point, parametric_sweep per α (undamped radiation limit and damped), the Case 2 PCV search
over (0.1, 0.7), finite-beam modes and moving-point response.
"""

from __future__ import annotations

import time

import numpy as np

import trackstab_exact as ts


def _t(f, *a, repeat=1, **k):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f(*a, **k)
        best = min(best, time.perf_counter() - t0)
    return best, out


def run():
    rows = []
    P2 = ts.TrackParams.preset("case2")
    xi = np.linspace(-50, 50, 20001)
    t, _ = _t(ts.steady_deflection, P2, 0.3, xi)
    rows.append({"task": "steady_deflection, 20001 ξ (case2, α = 0.3, undamped)", "seconds": f"{t:.3f}",
                 "per item": f"{1e6 * t / xi.size:.1f} µs/ξ"})
    t, _ = _t(ts.steady_deflection, P2, "0.3", "1.5", digits=30, repeat=3)
    rows.append({"task": "steady_deflection, digits = 30", "seconds": f"{t:.3f}", "per item": "1 point"})
    al = np.arange(0.1, 0.7, 0.001)
    t, _ = _t(ts.parametric_sweep, P2, al, progress=False)
    rows.append({"task": "parametric_sweep case2 undamped, 600 α", "seconds": f"{t:.2f}",
                 "per item": f"{1e3 * t / al.size:.2f} ms/α"})
    al2 = np.arange(0.1, 0.7, 0.01)
    for eta in ("0.01", "0.001"):
        t, _ = _t(ts.parametric_sweep, P2.with_damping(eta), al2, progress=False)
        rows.append({"task": f"parametric_sweep case2 η = {eta}, 60 α", "seconds": f"{t:.2f}",
                     "per item": f"{1e3 * t / al2.size:.1f} ms/α"})
    t, _ = _t(ts.pseudocritical_velocities, P2, alpha_range=(0.1, 0.7))
    rows.append({"task": "pseudocritical_velocities case2 (0.1, 0.7), step 1e-3", "seconds": f"{t:.2f}",
                 "per item": ""})
    t, m = _t(ts.finite_beam_modes, P2, 400, p_max=25)
    rows.append({"task": f"finite_beam_modes L = 400, {m.n_modes} modes", "seconds": f"{t:.3f}", "per item": ""})
    t, _ = _t(ts.finite_beam_response, P2, 0.3, modes=m, x0=50, n_tau=1000)
    rows.append({"task": "finite_beam_response, 1000 τ", "seconds": f"{t:.2f}",
                 "per item": f"{1e6 * t / (1000 * m.n_modes):.3f} µs/(τ·mode)"})
    return [("steady state and finite beam", rows)]
