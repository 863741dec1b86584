"""The ``>>>`` examples of every module of the package run and hold: one test per module, found by
walking the package (no hand-kept list), so a failing example names its module."""

from __future__ import annotations

import doctest
import importlib
import importlib.util
import pkgutil

import pytest

import trackstab_exact

# A module skipped here needs a stated reason.  ``__main__`` modules run the CLI when imported.
SKIPPED = {
    "trackstab_exact.cli.__main__": "importing it runs the command line",
}
# Modules whose import or examples need an optional extra: skipped when it is not installed.
NEEDS = {
    "trackstab_exact.parameter_atlas": ("distributed", "xarray", "zarr"),
}


def _module_names():
    names = ["trackstab_exact"]
    names += [info.name for info in pkgutil.walk_packages(trackstab_exact.__path__, "trackstab_exact.")]
    return sorted(n for n in names if n not in SKIPPED)


MODULES = _module_names()


def _needs(name):
    return next((extras for prefix, extras in NEEDS.items() if name == prefix or name.startswith(prefix + ".")),
                ())


def test_the_walk_finds_every_stage():
    stages = {n.split(".")[1] for n in MODULES if n.count(".") >= 1}
    assert {"_generated", "cli", "core", "equivalent_flexibility", "figures", "green", "instability",
            "parameter_atlas", "plotting", "resonance", "steady", "vehicles"} <= stages
    assert len(MODULES) > 100


@pytest.mark.parametrize("name", MODULES)
def test_module_examples(name):
    for extra in _needs(name):
        pytest.importorskip(extra)
    module = importlib.import_module(name)
    res = doctest.testmod(module, optionflags=doctest.ELLIPSIS, report=True)
    assert res.failed == 0, f"{name}: {res.failed} of {res.attempted} example(s) failed (printed above)"


def test_the_stages_have_examples():
    """Every stage holds examples, and the package as a whole holds many (a walk that silently found
    nothing would pass the per-module test)."""
    finder = doctest.DocTestFinder()
    counts = {}
    for name in MODULES:
        if any(importlib.util.find_spec(e) is None for e in _needs(name)):
            continue
        module = importlib.import_module(name)
        stage = name.split(".")[1] if "." in name else ""
        counts[stage] = counts.get(stage, 0) + sum(len(t.examples) for t in finder.find(module))
    for stage in ("cli", "core", "equivalent_flexibility", "figures", "green", "instability", "parameter_atlas",
                  "plotting", "resonance", "steady", "vehicles"):
        assert counts.get(stage, 0) > 0, stage
    assert sum(counts.values()) > 400


# Public functions without a ``>>>`` example, each with its reason.
NO_EXAMPLE = {
    "clear_caches": "empties the process caches; computes nothing",
    "process_caches": "lists the process caches; computes nothing",
    "set_progress_default": "a session setting",
    "progress_default": "a session setting",
    "reproduce_all": "draws every figure of the paper (minutes); run by tests/figures",
    "reproduce_figure": "draws one figure (seconds to minutes); run by tests/figures",
    "open_atlas": "needs a store written by an atlas run; run by tests/parameter_atlas",
}


def test_every_public_function_has_an_example():
    """Each function of ``ts.__all__`` shows a ``>>>`` example, or is listed above with its reason."""
    import inspect

    missing = []
    for name in trackstab_exact.__all__:
        obj = getattr(trackstab_exact, name)
        if inspect.isfunction(obj) and ">>>" not in (inspect.getdoc(obj) or ""):
            missing.append(name)
    assert sorted(missing) == sorted(NO_EXAMPLE)
