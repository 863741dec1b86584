"""The layers of the package: every import, at the top of a module or inside a function, points to
the same layer or one below it, and the modules import each other without a cycle.

``LAYERS`` is the one statement of the layering (ground first).  A module belongs to the layer of
the longest entry that names it or a package above it.  The imports are read from the source
(``ast``: top-level and lazy imports alike; ``if TYPE_CHECKING:`` blocks, which only annotate,
are left out).  ``ADMITTED`` lists the one edge that runs up: a result's ``.plot()`` calls the
plotting layer through :func:`trackstab_exact.results.draw` when it is called.

docs/architecture.md shows the same table between the markers ``<!-- layers -->`` and
``<!-- /layers -->``; ``python tests/interfaces/test_layers.py --write`` rewrites it from
``LAYERS``.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = "trackstab_exact"
DOC = ROOT / "docs" / "architecture.md"

#: (layer, what it holds, the modules and packages in it — relative to the package, "" the top)
LAYERS = (
    ("ground", "errors, numbers, precision, polynomial roots, compiled code, caches, cells of tables",
     ("errors", "version", "core", "progress", "cache", "paper_values", "records")),
    ("model", "the parameters and the generated polynomials",
     ("scaling", "params", "_generated")),
    ("guards", "the physics guards: the parameter check, static stability, damping",
     ("guards",)),
    ("results", "the shared behaviour of results: tables, records, physical units",
     ("physical_columns", "results")),
    ("flexibility and vehicles", "K(ξ, q) in every tier, the vehicle models",
     ("equivalent_flexibility", "vehicles")),
    ("stages", "one question of the paper each",
     ("resonance", "steady", "green", "finite_beam", "instability", "timeseries")),
    ("api", "the stages' public names, for the layers above",
     ("api",)),
    ("atlas", "sweeps over the track parameters (dask, Zarr)",
     ("parameter_atlas",)),
    ("plotting", "matplotlib drawings of results",
     ("plotting",)),
    ("figures", "the paper's figures",
     ("figures",)),
    ("package", "the package top: every public name",
     ("",)),
    ("cli", "the command line",
     ("cli",)),
)

#: the edges that run up: (importing module, imported module), each with its reason
ADMITTED = {
    ("trackstab_exact.results", "trackstab_exact.plotting"): "a result's .plot() (results.draw), at call time",
}


def modules() -> dict[str, Path]:
    """Dotted name → file of every module of the package (a package is its ``__init__``)."""
    out = {}
    for path in sorted((ROOT / PACKAGE).rglob("*.py")):
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _type_checking_nodes(tree) -> set:
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skip.update(id(n) for n in ast.walk(node))
    return skip


def _absolute(module: str, is_package: bool, node: ast.ImportFrom) -> str | None:
    if node.level == 0:
        return node.module
    base = module.split(".")
    base = base if is_package else base[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _owner(name: str, mods) -> str | None:
    while name and name not in mods:
        name = name.rpartition(".")[0]
    return name or None


def _lazy_table_imports(tree, mods) -> set:
    """The modules named by a lazy re-export table: a module-level ``SOURCES`` (module → names)
    or ``MODULES`` (name → module) dict whose modules are relative to the package (PEP 562
    ``__getattr__`` imports them at first use: api.py, the package top)."""
    out = set()
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) in ("SOURCES", "MODULES") for t in node.targets) \
                and isinstance(node.value, ast.Dict):
            for c in [*node.value.keys, *node.value.values]:
                if isinstance(c, ast.Constant) and isinstance(c.value, str) and c.value.startswith("."):
                    out.add(_owner(PACKAGE + c.value, mods))
    return out


def module_imports(name: str, source: str, is_package: bool, mods) -> set:
    """The modules of ``mods`` that the source of module ``name`` imports (top-level and lazy,
    including the lazy re-export tables of :func:`_lazy_table_imports`)."""
    tree = ast.parse(source)
    skip = _type_checking_nodes(tree)
    out = _lazy_table_imports(tree, mods)
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out.update(_owner(a.name, mods) for a in node.names if a.name.startswith(PACKAGE))
        elif isinstance(node, ast.ImportFrom):
            base = _absolute(name, is_package, node)
            if base and base.split(".")[0] == PACKAGE:
                out.update(_owner(f"{base}.{a.name}", mods) for a in node.names)
    return out - {name, None}


def imports() -> dict[str, set]:
    """Module → the package's modules it imports (top-level and lazy)."""
    mods = modules()
    return {name: module_imports(name, path.read_text(), path.name == "__init__.py", mods)
            for name, path in mods.items()}


def layer_of(module: str) -> int | None:
    """Index in LAYERS of the layer of ``module`` (None if no entry names it)."""
    rel = module[len(PACKAGE):].lstrip(".")
    best = None
    for i, (_, _, members) in enumerate(LAYERS):
        for m in members:
            if rel == m or (m and rel.startswith(m + ".")):
                if best is None or len(m) > best[1]:
                    best = (i, len(m))
    return None if best is None else best[0]


def _cycles(graph: dict) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(max(10000, sys.getrecursionlimit()))
    for v in graph:
        if v not in index:
            visit(v)
    return out


def layer_table() -> str:
    """The Markdown table of LAYERS (top layer first), as docs/architecture.md shows it."""
    rows = ["| layer | holds | modules (under `trackstab_exact/`) |", "|---|---|---|"]
    for name, what, members in reversed(LAYERS):
        shown = ", ".join(f"`{m}`" if m else "`__init__.py`" for m in members)
        rows.append(f"| {name} | {what} | {shown} |")
    return "\n".join(rows)


def test_every_module_has_a_layer():
    assert [m for m in modules() if layer_of(m) is None] == []


def test_imports_point_down():
    graph = imports()
    up = [f"{m} ({LAYERS[layer_of(m)][0]}) imports {t} ({LAYERS[layer_of(t)][0]})"
          for m, targets in sorted(graph.items()) for t in sorted(targets)
          if layer_of(t) > layer_of(m) and (m, t) not in ADMITTED]
    assert up == []


def test_admitted_edges_exist_and_are_lazy():
    """An admitted upward edge is still in the code (else drop it from the list), inside a function."""
    graph = imports()
    for (m, t) in ADMITTED:
        assert t in graph[m]
        tree = ast.parse(modules()[m].read_text())
        top_level = {n.module for n in tree.body if isinstance(n, ast.ImportFrom)}
        assert t not in top_level and t.rpartition(".")[0] not in top_level


def test_no_import_cycle():
    graph = {m: {t for t in ts if (m, t) not in ADMITTED} for m, ts in imports().items()}
    assert _cycles(graph) == []


def test_the_reader_sees_lazy_relative_and_type_checking_imports():
    """The reader finds an import inside a function and a relative one, and leaves out
    annotations-only imports — the check is only as good as this."""
    mods = modules()
    src = ("from typing import TYPE_CHECKING\n"
           "from .numbers import to_fraction\n"
           "if TYPE_CHECKING:\n    from trackstab_exact.params import TrackParams\n"
           "def f():\n    from trackstab_exact.cli import main\n    import trackstab_exact.green.sums\n")
    found = module_imports("trackstab_exact.core.checks", src, False, mods)
    assert found == {"trackstab_exact.core.numbers", "trackstab_exact.cli", "trackstab_exact.green.sums"}
    lazy = module_imports("trackstab_exact.api", 'SOURCES = {".figures": ("x",)}\nMODULES = {"p": "._generated"}\n',
                          False, mods)
    assert lazy == {"trackstab_exact.figures", "trackstab_exact._generated"}
    assert "trackstab_exact.instability" in imports()["trackstab_exact.api"]
    assert layer_of("trackstab_exact.cli") > layer_of("trackstab_exact.core.checks")


def test_architecture_doc_shows_the_table():
    text = DOC.read_text()
    start, end = text.index("<!-- layers -->"), text.index("<!-- /layers -->")
    assert text[start + len("<!-- layers -->"):end].strip() == layer_table()


if __name__ == "__main__":
    if "--write" in sys.argv:
        text = DOC.read_text()
        start, end = text.index("<!-- layers -->"), text.index("<!-- /layers -->")
        DOC.write_text(text[:start] + "<!-- layers -->\n" + layer_table() + "\n" + text[end:])
        print(f"wrote the layer table into {DOC}")
    else:
        print(layer_table())
