"""The layout rules for the whole package: modules of one job and at most ~600 lines,
functions a reader can hold in their head (at most 80 lines, the docstring aside).  The
generated code (``trackstab_exact/_generated``, written by ``make derive``) is exempt."""

from __future__ import annotations

import ast
from pathlib import Path

import trackstab_exact

PACKAGE = Path(trackstab_exact.__file__).parent
MAX_MODULE_LINES = 600
MAX_FUNCTION_LINES = 80


def _modules():
    return sorted(p for p in PACKAGE.rglob("*.py") if "_generated" not in p.parts)


def _body_lines(fn) -> int:
    """Lines of a function without its docstring."""
    first = fn.body[0]
    doc = 0
    if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(first.value.value, str):
        doc = first.end_lineno - first.lineno + 1
    return fn.end_lineno - fn.lineno + 1 - doc


def long_functions(source: str) -> list[tuple[str, int]]:
    return [(n.name, _body_lines(n)) for n in ast.walk(ast.parse(source))
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and _body_lines(n) > MAX_FUNCTION_LINES]


def test_no_module_over_600_lines():
    long = {str(m.relative_to(PACKAGE)): n for m in _modules()
            if (n := len(m.read_text(encoding="utf-8").splitlines())) > MAX_MODULE_LINES}
    assert not long, long


def test_no_function_over_80_lines():
    long = {str(m.relative_to(PACKAGE)): f for m in _modules() if (f := long_functions(m.read_text(encoding="utf-8")))}
    assert not long, long


def test_the_rules_can_fail():
    body = "\n".join(f"    x{i} = {i}" for i in range(80))
    assert long_functions(f'def f():\n    """doc"""\n{body}\n') == [("f", 81)]
    assert long_functions("def g():\n    return 1\n") == []
