"""The checkout is self-contained: no pointer to files outside it, every relative link resolves,
and docs/errata.md cites tests that exist."""

from __future__ import annotations

import ast
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ERRATA = ROOT / "docs" / "errata.md"

#: pointers to things a reader of the checkout cannot open (the developers' shared folder and notes)
OUTSIDE = [re.compile(p, re.I) for p in (r"\.\./shared", r"EQUATIONS\.md", r"DESIGN\.md", r"issue notes?\b",
                                          r"\bthe report\b", r"/work/")]
TEXT = (".py", ".md", ".toml", ".txt", ".ipynb", ".cfg", ".ini", "")


def _tracked():
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True).stdout.split()
    if not files:  # not a git checkout (e.g. an sdist): every file
        files = [str(p.relative_to(ROOT)) for p in ROOT.rglob("*") if p.is_file() and ".venv" not in p.parts]
    return [ROOT / f for f in files if Path(f).suffix in TEXT and Path(f).name != Path(__file__).name
            and (ROOT / f).is_file()]


def test_no_reference_to_files_outside_the_checkout():
    hits = []
    for path in _tracked():
        text = path.read_text(encoding="utf-8", errors="replace")
        for pat in OUTSIDE:
            for m in pat.finditer(text):
                line = text.count("\n", 0, m.start()) + 1
                hits.append(f"{path.relative_to(ROOT)}:{line}: {m.group(0)!r}")
    assert not hits, "pointers outside the checkout:\n" + "\n".join(hits)


def _links(md: Path):
    for target in re.findall(r"\]\(([^)\s]+)\)", md.read_text(encoding="utf-8")):
        if re.match(r"[a-z]+://|#|mailto:", target):
            continue
        yield target.split("#")[0]


EXECUTED = "docs/notebooks/"


def test_markdown_links_resolve():
    """Every relative link of README.md and docs/*.md names a file of the checkout (the executed
    notebooks: next test)."""
    missing = []
    for md in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for target in _links(md):
            if not target.startswith(EXECUTED) and not (md.parent / target).exists():
                missing.append(f"{md.relative_to(ROOT)} → {target}")
    assert not missing, "links to missing files:\n" + "\n".join(missing)


def test_readme_links_the_executed_notebooks():
    """README links each notebook's executed copy and its HTML, and they are committed (written by
    `make notebooks` at full resolution; this fails until that has been run and committed)."""
    links = set(_links(ROOT / "README.md"))
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for target in (f"{EXECUTED}{nb.name}", f"{EXECUTED}{nb.stem}.html"):
            assert target in links, f"README does not link {target}"
            assert (ROOT / target).exists(), f"{target} is missing: run `make notebooks` and commit docs/notebooks/"


def _test_names(path: Path) -> set:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return {n.name for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))
            and n.name.startswith("test")}


def _sections():
    text = ERRATA.read_text(encoding="utf-8")
    parts = re.split(r"^## ", text, flags=re.M)[1:]
    return [(p.splitlines()[0], p) for p in parts]


def test_errata_cites_existing_tests():
    ids = re.findall(r"`(tests/[\w/]+\.py)::(\w+)`", ERRATA.read_text(encoding="utf-8"))
    assert len(ids) >= 10
    for file, name in ids:
        path = ROOT / file
        assert path.exists(), file
        assert name in _test_names(path), f"{file}::{name} does not exist"


@pytest.mark.parametrize("topic", ["contact law", "Eq. 98", "Eqs. 114–117", "Fig. 22", "Appendix A", "Eq. 25",
                                   "Eq. 120", "Case 4"])
def test_every_erratum_has_a_test(topic):
    sections = [body for title, body in _sections() if topic.lower() in title.lower()]
    assert len(sections) == 1, f"no (or several) errata sections on {topic!r}"
    assert re.search(r"`tests/[\w/]+\.py::\w+`", sections[0]), f"the erratum on {topic!r} cites no test"


def test_errata_states_the_corrected_values():
    text = ERRATA.read_text(encoding="utf-8")
    for value in ("(κc/2)(z̃ − w̃(0, τ)) H(z̃ − w̃(0, τ))", "0.4157", "0.4517", "μs q̄", "+4κb",
                  "[0.447082277833485, 0.447102440003711]", "0.451710491628607", "κc = 9425.049"):
        assert value in text, value
