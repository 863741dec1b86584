"""The docstring examples of the Green's-function and steady-state stages run and hold (the
layout rules for every package are in tests/interfaces/test_layout.py and
test_import_contract.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

import trackstab_exact

PACKAGE = Path(trackstab_exact.__file__).parent
STAGES = ("green", "steady")


def _modules(stage):
    return sorted((PACKAGE / stage).glob("*.py"))




@pytest.mark.parametrize("stage", STAGES)
def test_docstring_examples_run(stage):
    """The >>> examples of every module of the stage run and hold (the public functions have one)."""
    import doctest
    import importlib

    attempted = 0
    for m in _modules(stage):
        res = doctest.testmod(importlib.import_module(f"trackstab_exact.{stage}.{m.stem}"))
        assert res.failed == 0, f"{m.name}: {res.failed} failing example(s)"
        attempted += res.attempted
    assert attempted >= 10
