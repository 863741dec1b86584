# ----------------------------------------------------------------------------
# GENERATED FILE - DO NOT EDIT BY HAND.
# Written by derivations/generate.py from derivations/model.py with
# SymPy 1.14.0.  Regenerate with `make derive`; `make derive-check`
# fails if this file differs from what the generator writes.
# Source digest (model.py + generate.py): c41d76a8a4f0d9cd
# ----------------------------------------------------------------------------
"""Generated coefficient functions (never edit by hand; run `make derive`)."""
from trackstab_exact._generated.polynomials import *  # noqa: F401,F403
from trackstab_exact._generated.polynomials import __all__  # noqa: F401
