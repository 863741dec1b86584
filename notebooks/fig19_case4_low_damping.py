# %% [markdown]
# # Fig. 19 — Case 4 at low damping: instability lines and the narrow unstable intervals
#
# Dimitrovová & Mazilu, *Materials* 2024, 17, 279, Sec. 5.4 (Fig. 19) and Sec. 5.5.
# **Case 4** of Table 3: μs = 3, μb = 10, κp = 0.03, κb = 0.1, ηs = 0 (ηN = 0), with equal damping
# ηp = ηb = ηf = 1e-4, 1e-6 and 1e-10. The paper's text: "five, six, and six branches … one of the
# branches is closed only for 1e-6 and 1e-10", and at ηM = 60, damping 1e-6, the stability limit
# α = 0.451710491628607 (stable at 0.4517, unstable at 0.4518).
#
# The paper does not state the window of its figure; we draw α ∈ [0.25, 0.8], ηM ≤ 10⁴.
# Everything below is computed with the package's public API through one helper,
# `trackstab_exact.figures.low_damping.low_damping_study`, which the notebooks of Figs. 17 and 18
# share. Run with `TRACKSTAB_FAST=1` for a quick check in a narrowed window (its counts are then
# *not* the paper's and are not compared with them). Results are cached in `.trackstab_cache/`.

# %%
# %matplotlib inline
import os

from trackstab_exact.figures.low_damping import low_damping_study

FAST = os.environ.get("TRACKSTAB_FAST") == "1"
study = low_damping_study(19, fast=FAST)
print(study.settings())

# %% [markdown]
# ## Moving-force critical velocities (exact, Sec. 3.3)
# The vertical lines of the figure: CV2, the false critical velocity FCV and CV3 lie within 0.02
# of each other — the crowded region the figure's inset zooms into.

# %%
print(study.resonances())

# %% [markdown]
# ## Instability lines at each damping level
# One colour per branch; the legend says where each branch enters and leaves the window and its
# lowest ηM. The panel of damping 1e-6 also draws the paper's mass ηM = 60 (dashed) with its
# unstable α-intervals shaded (▼ marks an interval too narrow to see at this scale).

# %%
study.figure()

# %%
print(study.counts())

# %% [markdown]
# ## Where our counts differ from the paper's
# The paper counts branches in a window it does not state. A branch that is a closed loop can
# reach above our cap ηM = 10⁴: inside our window it is then open (both ends leave through the
# top). The next cell re-traces each level with the cap raised 100-fold and lists the branches
# that close there: these loops are the paper's "closed" branches if the table shows them at
# the levels where the paper reports one (1e-6, 1e-10) and not at 1e-4. A branch with *stalled*
# ends (the table above) is a piece the continuation could not resolve at that damping; the
# count at that level is then not complete and is not a disagreement with the paper.

# %%
print(study.closing_above())

# %% [markdown]
# ## Critical velocity of the moving mass and every unstable interval (Sec. 5.5)
# The critical velocity is the lowest unstable α. The paper reports 0.451710491628607 for
# ηM = 60 at damping 1e-6; we reproduce that value to all its 15 digits as the start of an
# unstable interval, but a narrow unstable interval (width ≈ 2·10⁻⁵) lies below it, so the
# lowest unstable α is smaller. That interval is confirmed by the argument principle, by the
# branch count and by the D-decomposition of the Green's-function route; `docs/errata.md` lists
# it with the tests that show it.

# %%
print(study.critical_velocities())

# %%
print(study.intervals())

# %%
print(study.paper_limit())
