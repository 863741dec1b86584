# %% [markdown]
# # Fig. 19 — Case 4 at low damping: instability lines
#
# Dimitrovová & Mazilu, *Materials* 2024, 17, 279, Sec. 5.4 and Fig. 19.
# **Case 4** of Table 3: μs = 3, μb = 10, κp = 0.03, κb = 0.1, ηs = 0 (ηN = 0), with equal damping
# ηp = ηb = ηf = 1e-4, 1e-6 and 1e-10. The paper's text: "five, six, and six branches … one of the branches
# is closed only for 1e-6 and 1e-10" (the plotted windows are not stated; we use α ∈ [0.25, 0.8],
# ηM ≤ 10⁴), and the stability limit at ηM = 60, η = 1e-6 is α = 0.451710491628607 (Sec. 5.5).
#
# Everything below uses the public API only. Set `TRACKSTAB_FAST=1` for a coarse, quick run.

# %%
import os

import matplotlib.pyplot as plt

import trackstab_exact as ts
from trackstab_exact import plotting

FAST = os.environ.get("TRACKSTAB_FAST") == "1"
CASE = "case4"
DAMPINGS = ["1e-6"] if FAST else ["1e-4", "1e-6", "1e-10"]
ALPHA_RANGE = ("0.44", "0.47") if FAST else ("0.25", "0.8")
ETA_M_MAX = 1e4
SLICE_STEP = "0.01" if FAST else "0.005"
CV_RANGE = ALPHA_RANGE if FAST else ("0.05", "5")  # the whole range for the critical velocity
ETA_M_CHECK = [60] if FAST else [60, 600, 6000]

# %% [markdown]
# ## Moving-force critical velocities (exact, Sec. 3.3)

# %%
P0 = ts.TrackParams.preset(CASE)
resonances = ts.critical_velocities(P0, digits=20)
print(resonances)

# %% [markdown]
# ## Instability lines at each damping level (cached: delete `.trackstab_cache/` to recompute)

# %%
lines = {}
for eta in DAMPINGS:
    P = P0.with_damping(eta)
    lines[eta] = ts.cached_call(ts.instability_lines, P, ALPHA_RANGE, ETA_M_MAX, slice_step=SLICE_STEP,
                                executor="serial" if FAST else None, progress=False)
    print(f"η = {eta}: {lines[eta].n_branches} branches, {lines[eta].n_closed} closed")

# %%
fig, axes = plt.subplots(1, len(DAMPINGS), figsize=(5 * len(DAMPINGS), 4.5), squeeze=False,
                         constrained_layout=True)
for ax, eta in zip(axes[0], DAMPINGS):
    plotting.plot_instability_lines(lines[eta], resonances, ax=ax, eta_M_max=ETA_M_MAX)
    ax.set_title(f"{CASE}, ηp = ηb = ηf = {eta}")
fig

# %% [markdown]
# ## What the figure shows, next to the paper

# %%
paper = {"1e-4": (5, 0), "1e-6": (6, 1), "1e-10": (6, 1)}
rows = []
for eta in DAMPINGS:
    L = lines[eta]
    rows.append({"damping": eta, "branches": L.n_branches, "closed": L.n_closed,
                 "paper branches": paper[eta][0], "paper closed": paper[eta][1]})
print(ts.format_table(rows, "Branches in the window"))

# %%
rows = []
for eta_M in ETA_M_CHECK:
    try:
        cv = ts.cached_call(ts.mass_critical_velocity, P0.with_damping("1e-6"), eta_M, CV_RANGE, digits=15)
        rows.append({"damping": "1e-6", "ηM": eta_M, "critical α": str(cv.alpha), "q_M": str(cv.q)})
    except ValueError as err:  # no instability of this ηM in the range
        rows.append({"damping": "1e-6", "ηM": eta_M, "critical α": "none", "q_M": str(err)})
print(ts.format_table(rows, "Critical velocity of the moving mass (15 digits)"))
print("paper, ηM = 60: 0.451710491628607")

# %% [markdown]
# Every α-interval of instability (with the number of unstable components) for the first ηM above —
# narrow intervals at low damping are the point of this figure.

# %%
P_check = P0.with_damping(rows[0]["damping"])
print(ts.cached_call(ts.unstable_intervals, P_check, ETA_M_CHECK[0], CV_RANGE, progress=False))
