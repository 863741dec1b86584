"""The layout rules of issue 14 for the Green's-function and steady-state stages: files of one job
and at most ~600 lines, functions of at most 80 lines (docstring aside), and no import of another
module's private (underscore) name — the generated code ``trackstab_exact._generated`` is the one
sanctioned private import (the generated stage of the pipeline, written by `make derive`)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import trackstab_exact

PACKAGE = Path(trackstab_exact.__file__).parent
STAGES = ("green", "steady")
ALLOWED_PRIVATE = {"trackstab_exact._generated"}


def _modules(stage):
    return sorted((PACKAGE / stage).glob("*.py"))


def _private_imports(tree: ast.Module) -> list[str]:
    bad = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("trackstab_exact"):
            parts = node.module.split(".")
            for alias in node.names:
                full = f"{node.module}.{alias.name}"
                if full in ALLOWED_PRIVATE or node.module in ALLOWED_PRIVATE:
                    continue
                if alias.name.startswith("_") or any(p.startswith("_") for p in parts[1:]):
                    bad.append(f"from {node.module} import {alias.name}")
        elif isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == "trackstab_exact" and alias.name not in ALLOWED_PRIVATE \
                        and any(p.startswith("_") for p in parts[1:]):
                    bad.append(f"import {alias.name}")
    return bad


def _body_lines(fn: ast.FunctionDef) -> int:
    first = fn.body[0]
    if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(first.value.value, str):
        doc = first.end_lineno - first.lineno + 1
    else:
        doc = 0
    return fn.end_lineno - fn.lineno + 1 - doc


@pytest.mark.parametrize("stage", STAGES)
def test_stage_is_a_package_of_short_modules(stage):
    mods = _modules(stage)
    assert len(mods) >= 5
    long = {m.name: n for m in mods if (n := len(m.read_text(encoding="utf-8").splitlines())) > 600}
    assert not long, f"{stage}: modules over 600 lines: {long}"


@pytest.mark.parametrize("stage", STAGES)
def test_no_function_over_80_lines(stage):
    long = []
    for m in _modules(stage):
        for node in ast.walk(ast.parse(m.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and _body_lines(node) > 80:
                long.append(f"{m.name}:{node.name} ({_body_lines(node)} lines)")
    assert not long, long


@pytest.mark.parametrize("stage", STAGES)
def test_no_private_name_of_another_module_is_imported(stage):
    bad = {m.name: b for m in _modules(stage) if (b := _private_imports(ast.parse(m.read_text(encoding="utf-8"))))}
    assert not bad, bad


def test_the_checker_sees_a_private_import():
    """The rule can fail: it flags the seams it is meant to keep out."""
    tree = ast.parse("from trackstab_exact.params import _short\nfrom trackstab_exact import _numbers\n"
                     "import trackstab_exact._numbers\nfrom trackstab_exact import _generated as gen\n")
    assert _private_imports(tree) == ["from trackstab_exact.params import _short",
                                      "from trackstab_exact import _numbers", "import trackstab_exact._numbers"]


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
