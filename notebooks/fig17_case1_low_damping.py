# %% [markdown]
# # Fig. 17 — Case 1 at low damping: the sudden jump of the critical velocity
#
# Dimitrovová & Mazilu, *Materials* 2024, 17, 279, Sec. 5.4 (Fig. 17).
# **Case 1** of Table 3: μs = 6, μb = 35, κp = 300, κb = 7, ηs = 0 (ηN = 0), with equal damping
# ηp = ηb = ηf = 1e-4 and 1e-10: the initial part of the first branch. The paper: "for realistic
# ηM, there is a sudden jump, and two more closed intervals of instability appear at a specific
# damping value, covering α-values significantly lower than the previous ones".
#
# The paper does not state the window of its figure; we draw α ∈ [0.14, 0.63], ηM ≤ 10⁵ (CV1 ≈ 0.151
# to CV2 ≈ 0.627). Everything below is computed with the package's public API through one helper,
# `trackstab_exact.figures.low_damping.low_damping_study`, which the notebooks of Figs. 18 and 19
# share. Run with `TRACKSTAB_FAST=1` for a quick check in a narrowed window at damping 1e-4 only
# (its counts are then not the paper's). Results are cached in `.trackstab_cache/`.

# %%
# %matplotlib inline
import os

from trackstab_exact.figures.low_damping import low_damping_study

FAST = os.environ.get("TRACKSTAB_FAST") == "1"
study = low_damping_study(17, fast=FAST)
print(study.settings())

# %% [markdown]
# ## Moving-force critical velocities (exact, Sec. 3.3)
# CV1 ≈ 0.1509 and the false critical velocity FCV ≈ 0.1522 lie 0.0013 apart — the inset of the
# figure zooms into them.

# %%
print(study.resonances())

# %% [markdown]
# ## Instability lines at each damping level
# One colour per branch; the legend says where each branch enters and leaves the window and its
# lowest ηM; closed branches are drawn thick with ● at their lowest ηM.

# %%
study.figure()

# %%
print(study.counts())

# %% [markdown]
# ## What the paper says and what we compare
# The paper gives no branch count for Fig. 17, only the "two more closed intervals of instability"
# at 1e-10, so the table above has no paper column to compare. The sudden jump is a statement
# about the critical velocity: at damping 1e-10 a mass of realistic ηM becomes unstable at a much
# lower α than at 1e-4. The next cell computes the critical velocity of the moving mass at both
# levels for ηM = 60, 600, 6000 in α ∈ [0.05, 5] — the jump shows as a lower critical α at 1e-10.
# A row whose note shows an error is a computation that did not finish; it is shown, never
# replaced by a guess. (A branch with *stalled* ends in the table above is likewise an unresolved
# piece of the continuation at that damping.)

# %%
print(study.critical_velocities())

# %% [markdown]
# Every unstable α-interval at the first checked level and mass — the closed intervals of
# instability the paper describes appear here as separate rows.

# %%
print(study.intervals())
