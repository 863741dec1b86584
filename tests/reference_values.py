"""The paper's reference values: one table, kept in trackstab_exact/paper_values.py."""

from trackstab_exact.paper_values import *  # noqa: F401,F403
