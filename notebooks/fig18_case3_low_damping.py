# %% [markdown]
# # Fig. 18 — Case 3 at low damping: instability lines
#
# Dimitrovová & Mazilu, *Materials* 2024, 17, 279, Sec. 5.4 (Fig. 18) and Sec. 5.5.
# **Case 3** of Table 3: μs = 6, μb = 5, κp = 0.03, κb = 3, ηs = 0 (ηN = 0), with equal damping
# ηp = ηb = ηf = 1e-4, 1e-5 and 1e-10. The paper's text: "six, six, and seven branches … Each
# mentioned case has one of the branches closed". At damping 0.01 and ηM = 60 the paper finds the
# stability limit between α = 0.46369 (stable) and 0.46370 (unstable).
#
# The paper does not state the window of its figure; we draw α ∈ [0.25, 0.8], ηM ≤ 10⁴.
# Everything below is computed with the package's public API through one helper,
# `trackstab_exact.figures.low_damping.low_damping_study`, which the notebooks of Figs. 17 and 19
# share. Run with `TRACKSTAB_FAST=1` for a quick check in a narrowed window (its counts are then
# *not* the paper's and are not compared with them). Results are cached in `.trackstab_cache/`.

# %%
# %matplotlib inline
import os

from trackstab_exact.figures.low_damping import low_damping_study

FAST = os.environ.get("TRACKSTAB_FAST") == "1"
study = low_damping_study(18, fast=FAST)
print(study.settings())

# %% [markdown]
# ## Moving-force critical velocities (exact, Sec. 3.3)
# CV2 ≈ 0.445 and the close pair FCV ≈ 0.7455, CV3 ≈ 0.7500 are the vertical lines of the figure;
# the pseudocritical velocity PCV1 ≈ 0.404 (Table 3) is drawn dashed.

# %%
print(study.resonances())

# %% [markdown]
# ## Instability lines at each damping level
# One colour per branch; the legend says where each branch enters and leaves the window and its
# lowest ηM; closed branches are drawn thick with ● at their lowest ηM. The inset zooms into the
# region just above CV2 where the branches crowd at low damping.

# %%
study.figure()

# %%
print(study.counts())

# %% [markdown]
# ## Where our counts differ from the paper's
# The paper counts branches in a window it does not state, so a count can differ for three
# reasons, each checked here rather than assumed:
#
# 1. **the ηM cap** — a closed loop whose top lies above our cap ηM = 10⁴ is open inside our
#    window (both ends leave through the top); the next cell re-traces each level with the cap
#    raised 100-fold and lists the loops that close there;
# 2. **arcs counted separately** — one of our branches can look like two arcs in a printed figure
#    where it leaves the window briefly (compare the legend's "a dip in from the top" entries
#    with the paper's figure);
# 3. **unresolved pieces** — at 1e-10 the continuation can stall where two singular frequencies
#    cross; a level whose table row shows *stalled* ends has an incomplete count, which is not a
#    disagreement with the paper.

# %%
print(study.closing_above())

# %% [markdown]
# ## Critical velocity of the moving mass (Sec. 5.5)
# At damping 0.01 (the paper's Fig. 20/21 setting) the lowest unstable α for ηM = 60 should lie
# between the paper's 0.46369 (stable) and 0.46370 (unstable); the last cell checks that the
# start of our unstable interval lies there.

# %%
print(study.critical_velocities())

# %%
print(study.intervals())

# %%
print(study.paper_limit())
