"""The import contract: no module of trackstab_exact uses a private name of another module.

Data flows one way (params → _generated → core → stages → results → plots/CLI) through public
names only.  A module may use its own private names; it may not reach into another module's
(``_``-prefixed functions, classes, constants, or ``_``-prefixed modules) — seams such as
(``steady`` calling ``resonance._build_system``, ``resonance`` importing
``params._fmt``, …).  Checked statically on the source (``ast``), so it also sees imports inside
functions:

* ``from trackstab_exact.x import _y``, ``from .x import _y``, ``from ..x import _y``;
* ``import trackstab_exact._x`` / ``from trackstab_exact import _x`` / ``from . import _x``
  (a private module, or a private name of a package ``__init__``);
* ``m._y`` where ``m`` is bound by an import to a module of the package (``import
  trackstab_exact.x as m``, ``from trackstab_exact import x as m``, ``from . import x``), and the
  dotted form ``trackstab_exact.x._y``.

Allowed: anything from ``trackstab_exact._generated`` (the generated polynomials are the one
private source everybody reads) and dunder names (``__version__``).  A package ``__init__``
re-exporting from its own submodules is held to the same rule: public names only.

Run ``python tests/interfaces/test_import_contract.py`` for the list grouped by module.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = "trackstab_exact"
PKG_DIR = ROOT / PACKAGE
#: private names that every module may import: the generated polynomials
ALLOWED_PRIVATE = {"_generated"}


@dataclass(frozen=True)
class Violation:
    module: str      # the importing module (dotted)
    line: int
    target: str      # dotted name of what is used, e.g. trackstab_exact.resonance._build_system
    how: str         # "from-import", "import" or "attribute"

    def __str__(self):
        return f"{self.module}:{self.line}: {self.target} ({self.how})"


def _modules() -> dict[str, Path]:
    """Dotted name → file of every module of the package (a package is its ``__init__``)."""
    out = {}
    for path in sorted(PKG_DIR.rglob("*.py")):
        rel = path.relative_to(ROOT).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _is_private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _private_part(dotted: str) -> str | None:
    """The first private component of a dotted name inside the package (None: all public or
    allowed)."""
    parts = dotted.split(".")
    if parts[0] != PACKAGE:
        return None
    for p in parts[1:]:
        if p in ALLOWED_PRIVATE:
            return None          # everything under _generated is allowed
        if _is_private(p):
            return p
    return None


def _resolve_from(module: str, is_package: bool, node: ast.ImportFrom) -> str | None:
    """The absolute dotted module of ``from <...> import``; None outside the package."""
    if node.level == 0:
        base = node.module or ""
        return base if base == PACKAGE or base.startswith(PACKAGE + ".") else None
    pkg = module.split(".") if is_package else module.split(".")[:-1]
    up = node.level - 1
    if up:
        pkg = pkg[:-up]
    return ".".join(pkg + ([node.module] if node.module else []))


def _owner(dotted: str, modules: dict) -> str | None:
    """The longest prefix of ``dotted`` that is a module of the package."""
    parts = dotted.split(".")
    for k in range(len(parts), 0, -1):
        cand = ".".join(parts[:k])
        if cand in modules:
            return cand
    return None


def _chain(node: ast.AST) -> list[str] | None:
    """``a.b.c`` → ["a", "b", "c"] for a chain of attribute accesses on a name."""
    out = []
    while isinstance(node, ast.Attribute):
        out.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        out.append(node.id)
        return out[::-1]
    return None


def _violations_in(module: str, path: Path, modules: dict) -> list[Violation]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    is_package = path.name == "__init__.py"
    found = []
    bound = {}      # local name → dotted name of a package module it is bound to

    def check(dotted, line, how):
        if _private_part(dotted) is None:
            return
        owner = _owner(dotted, modules)
        if owner == module:  # a module's own private names
            return
        found.append(Violation(module, line, dotted, how))

    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            base = _resolve_from(module, is_package, node)
            if base is None:
                continue
            check(base, node.lineno, "from-import")
            for a in node.names:
                if a.name == "*":
                    continue
                full = f"{base}.{a.name}"
                if _private_part(base) is None:
                    check(full, node.lineno, "from-import")
                if full in modules:
                    bound[a.asname or a.name] = full
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name == PACKAGE or a.name.startswith(PACKAGE + "."):
                    check(a.name, node.lineno, "import")
                    if a.asname:
                        bound[a.asname] = a.name
                    else:
                        bound[a.name.split(".")[0]] = a.name.split(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and _is_private(node.attr):
            ch = _chain(node)
            if not ch or ch[0] not in bound:
                continue
            dotted = ".".join([bound[ch[0]]] + ch[1:])
            if _owner(".".join(dotted.split(".")[:-1]), modules) == ".".join(dotted.split(".")[:-1]):
                # the object before the private attribute is itself a module of the package
                if _private_part(".".join(dotted.split(".")[:-1])) is None:
                    check(dotted, node.lineno, "attribute")
    return found


def find_violations() -> list[Violation]:
    """Every use of another module's private name in the package, sorted by module and line."""
    modules = _modules()
    out = []
    for mod, path in modules.items():
        out.extend(_violations_in(mod, path, modules))
    return sorted(set(out), key=lambda v: (v.module, v.line, v.target))


def report(violations) -> str:
    by_mod = {}
    for v in violations:
        by_mod.setdefault(v.module, []).append(v)
    lines = [f"{len(violations)} uses of another module's private name in {len(by_mod)} modules:"]
    for mod, vs in by_mod.items():
        lines.append(f"  {mod} ({len(vs)})")
        lines += [f"    line {v.line}: {v.target} ({v.how})" for v in vs]
    return "\n".join(lines)


def test_no_module_uses_a_private_name_of_another():
    violations = find_violations()
    assert not violations, report(violations)


# ------------------------------------------------------------------ the checker itself
def _check_source(tmp_path, files: dict) -> list[str]:
    """Run the checker on a made-up package (relative file name → source)."""
    global PKG_DIR, ROOT
    old = PKG_DIR, ROOT
    ROOT, PKG_DIR = tmp_path, tmp_path / PACKAGE
    try:
        for rel, src in files.items():
            p = PKG_DIR / rel
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(src, encoding="utf-8")
        return [v.target for v in find_violations()]
    finally:
        PKG_DIR, ROOT = old


def test_the_checker_sees_every_form(tmp_path):
    found = _check_source(tmp_path, {
        "__init__.py": "from trackstab_exact.a import public\nfrom .a import _hidden\n__version__ = '1'\n",
        "_generated/__init__.py": "_coef = 1\n",
        "_helpers.py": "x = 1\n",
        "a.py": "_hidden = 1\npublic = 2\n_own = 3\ny = _own\n",
        "b.py": ("from trackstab_exact.a import _hidden, public\n"
                 "from trackstab_exact._generated import _coef\n"
                 "from trackstab_exact import _generated as gen, __version__\n"
                 "from trackstab_exact import a as mod_a\n"
                 "import trackstab_exact.a\n"
                 "import trackstab_exact._helpers\n"
                 "def f():\n"
                 "    from .a import _hidden as h\n"
                 "    u = mod_a._hidden, mod_a.public, gen._coef, h\n"
                 "    return trackstab_exact.a._hidden, u\n"),
        "sub/__init__.py": "from .c import _x\nfrom .c import ok\n",
        "sub/c.py": "_x = 1\nok = 2\nfrom ..a import _hidden\nfrom .. import a\nz = a._hidden\n",
    })
    assert sorted(found) == sorted([
        "trackstab_exact.a._hidden",            # __init__: from .a import _hidden
        "trackstab_exact.a._hidden",            # b: from trackstab_exact.a import _hidden
        "trackstab_exact._helpers",             # b: import of a private module
        "trackstab_exact.a._hidden",            # b: from .a import _hidden (inside a function)
        "trackstab_exact.a._hidden",            # b: mod_a._hidden
        "trackstab_exact.a._hidden",            # b: trackstab_exact.a._hidden
        "trackstab_exact.sub.c._x",             # sub/__init__: re-export of a private name
        "trackstab_exact.a._hidden",            # sub/c: from ..a import _hidden
        "trackstab_exact.a._hidden",            # sub/c: a._hidden
    ]), found


if __name__ == "__main__":
    print(report(find_violations()))
