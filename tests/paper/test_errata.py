"""Checks behind docs/errata.md that no other test makes (each entry there cites its tests)."""

from __future__ import annotations

import pytest

import trackstab_exact as ts
from reference_values import CASE4_LIMIT, FIG22

CASE4 = ts.TrackParams.preset("case4").with_damping(CASE4_LIMIT["damping"])
EM = CASE4_LIMIT["eta_M"]


def test_fig22_caption_alphas_are_a_typo():
    """Fig. 22 shows a stable and an unstable response; its caption's α = 0.4157 / 0.4158 are
    both stable, the text's 0.4517 / 0.4518 (FIG22) are stable / unstable."""
    for a in ("0.4157", "0.4158"):
        assert ts.stability(CASE4, a, EM) == 0
        assert ts.d_decomposition(CASE4, a, EM).stable
    stable, unstable = FIG22["alphas"]
    assert ts.stability(CASE4, stable, EM) == 0 and ts.stability(CASE4, unstable, EM) > 0
    assert sorted("0.4157") == sorted(stable) and sorted("0.4158") == sorted(unstable)  # digits swapped


@pytest.mark.parametrize("alpha,stable", [("0.44706", True), ("0.44709", False), ("0.44712", True)])
def test_narrow_case4_interval_by_the_green_route(alpha, stable):
    """The narrow interval below the paper's limit, by the Green's-function D-decomposition
    (h_j, r_j; independent of K's residues): unstable inside, stable on either side."""
    d = ts.d_decomposition(CASE4, alpha, EM)
    assert d.stable is stable
    assert d.unstable_roots == (0 if stable else 2)
