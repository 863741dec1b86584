"""Words that do not age: the package, its tests, the README and the documentation pages say what
the code does, never cite a tracker number or tell the history of a change (that belongs in
CHANGELOG.md and the commit log).

The scan covers trackstab_exact/**/*.py, tests/**/*.py, bench/*.py, scripts/*, derivations/*.py,
README.md and docs/*.md, except
CHANGELOG.md and docs/errata.md (dated logs of changes: :data:`UNSCANNED`) and this file,
which has to spell the patterns out.  Only
phrases are banned: a word with a technical meaning ("now" as in "the step running now", "used
to" as in "the value used to start Newton") is matched only in the phrases that tell a history.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

#: (regex, what it catches); matched case-insensitively line by line
PATTERNS = [
    (r"\bissues?[\s_-]*#?\d+", "a tracker number"),
    (r"\b(?:pull request|PR)\s*#?\d+", "a tracker number"),
    (r"(?<![\w&/])#\d{2,}\b(?!\s*[0-9a-f])", "a tracker number"),
    (r"\bthe issue's\b", "a tracker reference"),
    (r"\b(?:on|against|of) branch `[\w./-]+`", "a development branch"),
    (r"\bbranch `[\w./-]*(?:redesign|wt-|feature|fix)[\w./-]*`", "a development branch"),
    (r"\bformer(?:ly)?\b", "history"),
    (r"\bas before\b", "history"),
    (r"\bpreviously\b", "history"),
    (r"\bno longer\b", "history"),
    (r"\banymore\b", "history"),
    (r"\bused to (?:be|fail|run|miss|give|raise|print|return|take|say)\b", "history"),
    (r"\b(?:it|this|that|which|they) used to\b", "history"),
    (r"\bwas \w+ itself\b", "history"),
    (r"\b(?:is|are|works|work|was|were|certified|refused|honoured|fixed|raises|gives) now\b", "history"),
    (r"\bnow (?:works|gives|raises|returns|says|refuses|certifies|is an alias|an alias)\b", "history"),
    (r"(?:^|[.;:]\s+|\(\s*)now\b,?\s+(?:the|it|a|an|this|that|every|each)\b", "history"),
    (r"\b(?:was|were|has been|have been) (?:renamed|removed|replaced|changed|fixed)\b", "history"),
    (r"\bthe old (?:name|names|code|cap|route|version|behaviou?r|fixed)\b", "history"),
    (r"\bthe new (?:name|names|code|version|behaviou?r)\b", "history"),
    (r"\bsince (?:the|this) (?:change|fix|rewrite|refactor)\b", "history"),
]
#: dated logs of changes, history by design
UNSCANNED = {
    "CHANGELOG.md": "the release history",
    "errata.md": "the dated list of corrections to the paper and to this code (docs/errata.md)",
}
COMPILED = [(re.compile(p, re.IGNORECASE), why) for p, why in PATTERNS]


def _files():
    files = sorted((ROOT / "trackstab_exact").rglob("*.py")) + sorted((ROOT / "tests").rglob("*.py"))
    files += sorted((ROOT / "bench").glob("*.py")) + sorted(f for f in (ROOT / "scripts").glob("*") if f.is_file())
    files += sorted((ROOT / "derivations").glob("*.py"))
    files += [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
    return [f for f in files if f.resolve() != Path(__file__).resolve() and f.name not in UNSCANNED]


def _hits(lines):
    for i, line in enumerate(lines, 1):
        for rx, why in COMPILED:
            m = rx.search(line)
            if m:
                yield i, m.group(0), why


def test_no_tracker_numbers_or_history_words():
    found = []
    for f in _files():
        for i, word, why in _hits(f.read_text(encoding="utf-8").splitlines()):
            found.append(f"{f.relative_to(ROOT)}:{i}: {word!r} ({why})")
    assert not found, "say what the code does, not its history:\n" + "\n".join(found)


def test_the_scan_covers_the_package_tests_and_docs():
    names = {f.relative_to(ROOT).as_posix() for f in _files()}
    assert "README.md" in names and "trackstab_exact/__init__.py" in names
    assert any(n.startswith("docs/") for n in names) and any(n.startswith("tests/") for n in names)
    assert any(n.startswith("bench/") for n in names) and any(n.startswith("scripts/") for n in names)
    assert "tests/interfaces/test_wording.py" not in names


@pytest.mark.parametrize("line", [
    "see issue 14 for the seams", "(Issue #7)", "the issue-11 workloads", "the issue's formula is right", "the former name",
    "behaves as before", "it previously raised", "it is no longer needed", "it used to fail here",
    "that was R itself", "15.0 is refused now", "now the asymptote is left", "a name was renamed",
    "the old fixed cap", "fixed in PR #12", "which used to start above the cap",
    "re-checked against branch `redesign-inst`", "merged from branch `wt-k30`",
])
def test_the_patterns_catch_history(line):
    assert list(_hits([line])), line


@pytest.mark.parametrize("line", [
    "the statement running now (the one that led here)", "the value used to start Newton",
    "a neighbour's α could be used to skip work", "K with ηM replaced by η_v(q̄)",
    "datetime.now(timezone.utc)", "compile the kernel now, e.g. before forking workers",
    "an issue of precision", "the color #1f77b4", "in place of the rigid mass",
    "the onset jumps from one branch to another", "the branch `N` counts",
])
def test_the_patterns_spare_technical_words(line):
    assert not list(_hits([line])), line
