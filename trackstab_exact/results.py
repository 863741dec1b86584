"""Shared behaviour of result objects: print as an aligned table, convert to records/CSV/pandas.

A result class (a frozen dataclass) mixes in :class:`TableMixin` and implements
``to_records() -> list[dict]`` (one dict per row, plain str/int/float/mpf values).
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

__all__ = ["TableMixin", "format_table"]


def _cell(v) -> str:
    if isinstance(v, float):
        return f"{v:.10g}"
    return str(v)


def format_table(rows: list[dict], title: str | None = None) -> str:
    """Aligned plain-text table of a list of dicts (columns from the first row)."""
    out = []
    if title:
        out.append(title)
    if not rows:
        out.append("(empty)")
        return "\n".join(out)
    cols = list(rows[0])
    cells = [[_cell(r.get(c, "")) for c in cols] for r in rows]
    widths = [max(len(c), *(len(row[i]) for row in cells)) for i, c in enumerate(cols)]
    out.append("  ".join(c.ljust(w) for c, w in zip(cols, widths)).rstrip())
    out.append("  ".join("-" * w for w in widths))
    for row in cells:
        out.append("  ".join(v.ljust(w) for v, w in zip(row, widths)).rstrip())
    return "\n".join(out)


class TableMixin:
    """Adds ``__str__`` (table), ``to_frame()`` (pandas, optional) and ``to_csv(path)``."""

    table_title: str | None = None

    def to_records(self) -> list[dict]:  # pragma: no cover - implemented by subclasses
        raise NotImplementedError

    def __str__(self) -> str:
        return format_table(self.to_records(), self.table_title)

    def to_frame(self):
        """A pandas DataFrame of :meth:`to_records` (needs the optional ``pandas``)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover
            raise ImportError("to_frame() needs pandas: pip install 'trackstab_exact[frames]'; "
                              "to_records() gives the same rows without it") from e
        return pd.DataFrame(self.to_records())

    def to_csv(self, path=None) -> str:
        """Write the rows as CSV to ``path`` (if given) and return the CSV text."""
        rows = self.to_records()
        buf = io.StringIO()
        if rows:
            w = csv.DictWriter(buf, fieldnames=list(rows[0]))
            w.writeheader()
            for r in rows:
                w.writerow({k: _cell(v) for k, v in r.items()})
        text = buf.getvalue()
        if path is not None:
            Path(path).write_text(text)
        return text
