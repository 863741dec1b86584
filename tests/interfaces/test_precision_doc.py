"""docs/precision.md cannot go stale: its table and its skip list together name every public
name of ``trackstab_exact.__all__`` exactly once, and name nothing else."""

from __future__ import annotations

import re
from pathlib import Path

import trackstab_exact as ts

DOC = Path(__file__).resolve().parents[2] / "docs" / "precision.md"
TABLE_HEADING = "## The table"
SKIP_HEADING = "## Names without a precision contract"


def _section(text: str, heading: str) -> str:
    start = text.index(heading) + len(heading)
    nxt = text.find("\n## ", start)
    return text[start:] if nxt < 0 else text[start:nxt]


def _table_names(text: str) -> list[str]:
    """The first cell of every row of the table (a name in backticks)."""
    rows = [ln for ln in _section(text, TABLE_HEADING).splitlines() if ln.startswith("|")]
    names = []
    for ln in rows[2:]:  # header and separator
        m = re.match(r"\|\s*`([A-Za-z_][A-Za-z0-9_]*)`\s*\|", ln)
        assert m, f"a table row does not start with a name in backticks: {ln[:80]!r}"
        names.append(m.group(1))
    return names


def _skip_names(text: str) -> list[str]:
    return re.findall(r"`([A-Za-z_][A-Za-z0-9_]*)`", _section(text, SKIP_HEADING))


def test_table_and_skip_list_cover_all_exactly_once():
    text = DOC.read_text(encoding="utf-8")
    table, skip = _table_names(text), _skip_names(text)
    public = set(ts.__all__)
    assert table, "the precision table is empty"
    dup = sorted({n for n in table + skip if (table + skip).count(n) > 1})
    assert not dup, f"named more than once in the table and the skip list: {dup}"
    unknown = sorted(set(table + skip) - public)
    assert not unknown, f"docs/precision.md names what trackstab_exact.__all__ does not export: {unknown}"
    missing = sorted(public - set(table) - set(skip))
    assert not missing, f"public names neither in the precision table nor in its skip list: {missing}"


def test_table_rows_are_callables():
    """Only functions and classes that compute something have a row (data goes to the skip list)."""
    text = DOC.read_text(encoding="utf-8")
    not_callable = [n for n in _table_names(text) if not callable(getattr(ts, n))]
    assert not not_callable, f"table rows that are not callables: {not_callable}"
