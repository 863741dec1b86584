"""The caches of a process are listed in one place (core/caches.py) and emptied by ts.clear_caches()."""

from __future__ import annotations

import ast
from pathlib import Path

import trackstab_exact as ts
from trackstab_exact.core.caches import memoized, process_caches, register

PKG = Path(ts.__file__).resolve().parent


def _sources():
    return [(p, ast.parse(p.read_text())) for p in sorted(PKG.rglob("*.py"))]


def test_every_memoized_function_is_registered():
    """No lru_cache or functools.cache outside core/caches.py: a cache goes through memoized()."""
    found = []
    for path, tree in _sources():
        if path.name == "caches.py":
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr in ("lru_cache", "cache") and \
                    isinstance(node.value, ast.Name) and node.value.id == "functools":
                found.append(f"{path.relative_to(PKG)}:{node.lineno}")
            if isinstance(node, ast.ImportFrom) and node.module == "functools" and \
                    any(a.name in ("lru_cache", "cache") for a in node.names):
                found.append(f"{path.relative_to(PKG)}:{node.lineno}")
    assert found == []


def _mutable(value) -> bool:
    """An empty dict or set, or a list of None slots: a container filled as the process runs."""
    return ((isinstance(value, ast.Dict) and not value.keys)
            or (isinstance(value, ast.List) and value.elts
                and all(isinstance(e, ast.Constant) and e.value is None for e in value.elts))
            or (isinstance(value, ast.Call) and isinstance(value.func, ast.Name) and value.func.id in ("dict", "set")
                and not value.args))


def test_module_level_caches_are_registered():
    """A module-level empty dict or set, or [None, …] slots, named like a constant (``_SCANNED``), is a cache:
    its module registers it (its name appears in a register(...) call)."""
    missing = []
    for path, tree in _sources():
        if path.name == "caches.py":  # the registry itself
            continue
        registered = {n.id for call in ast.walk(tree) if isinstance(call, ast.Call)
                      and getattr(call.func, "id", None) == "register" for n in ast.walk(call) if isinstance(n, ast.Name)}
        for node in tree.body:
            targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(node, ast.AnnAssign) else []
            value = getattr(node, "value", None)
            for t in targets:
                if isinstance(t, ast.Name) and t.id.lstrip("_").isupper() and value is not None and _mutable(value) \
                        and not t.id.startswith("__") and t.id not in registered:
                    missing.append(f"{path.relative_to(PKG)}: {t.id}")
    assert missing == [], "module-level caches not registered in core/caches.py"


def test_clear_caches_empties_them_and_results_stay():
    P = ts.TrackParams.preset("case4").with_damping("1e-2")
    first = ts.mass_critical_velocity(P, 60)
    sizes = {c.name: c.size() for c in process_caches()}
    assert sizes["instability.slices: complete slice scans"] > 0 and sizes["equivalent_flexibility.model: exact tables of K"] > 0
    cleared = ts.clear_caches()
    for c in process_caches():
        if c.name in cleared:
            assert c.size() in (0, None), c.name
        else:
            assert c.kind == "compiled"
    again = ts.mass_critical_velocity(P, 60)
    assert (again.alpha, again.alpha_err, again.q) == (first.alpha, first.alpha_err, first.q)


def test_register_and_memoized_list_a_new_cache():
    store = {}
    register("test: a dict", store.clear, lambda: len(store))

    @memoized("test: a function", maxsize=4)
    def square(x):
        return x * x

    store[1] = 2
    square(3)
    by_name = {c.name: c for c in process_caches()}
    assert by_name["test: a dict"].size() == 1 and by_name["test: a function"].size() == 1
    ts.clear_caches()
    assert by_name["test: a dict"].size() == 0 and by_name["test: a function"].size() == 0
