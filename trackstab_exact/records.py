"""Cells and records of result tables: display text, CSV text, and the rows as numbers.

One rule for every result (:mod:`trackstab_exact.results`): :func:`cell_text` prints a value,
:func:`csv_text` writes it with every digit it holds, :func:`numeric_cell` reads it as a number
(with its exact decimal where a float does not hold it), :func:`numeric_records` and
:func:`records_to_frame` apply that to whole rows (``to_records()``, ``to_frame()``).
"""

from __future__ import annotations

import math
import numbers
import re
from dataclasses import dataclass
from fractions import Fraction

import flint
import mpmath
import numpy as np

from trackstab_exact.core.numbers import exact_text, is_terminating

__all__ = ["cell_text", "csv_text", "fraction_text", "format_table", "numeric_cell", "numeric_records",
           "records_to_frame"]

LOG10_2 = math.log10(2)
_NUM_RE = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$")


# ------------------------------------------------------------------------------ cells
def fraction_text(f: Fraction, sig: int = 20) -> str:
    """A Fraction as an exact decimal when it terminates, else to ``sig`` significant digits."""
    if f.denominator == 1 or is_terminating(f):
        return exact_text(f)
    with mpmath.workdps(sig + 5):
        return mpmath.nstr(mpmath.mpf(f.numerator) / f.denominator, sig)


def cell_text(v) -> str:
    """Display text of one value (tables)."""
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v))
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.10g}"
    if isinstance(v, Fraction):
        return fraction_text(v)
    return str(v)


def csv_text(v) -> str:
    """CSV text of one value: decimals, every digit the value holds."""
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, Fraction):
        return fraction_text(v, 30)
    if isinstance(v, mpmath.mpf):
        return mpmath.nstr(v, max(15, int(v.context.prec * LOG10_2)), strip_zeros=False)
    if isinstance(v, flint.arb):
        return v.mid().str(max(15, int(flint.ctx.prec * LOG10_2)), radius=False)
    if isinstance(v, (complex, np.complexfloating)):
        c = complex(v)
        return f"{c.real!r}{c.imag:+}j"
    return str(v)


def format_table(rows: list[dict], title: str | None = None, *, footer: str | None = None) -> str:
    """Aligned plain-text table of a list of dicts (columns from the first row).

    A row may be ``None``: it prints as a line of ``...`` (the elided middle of a long table).

    Examples
    --------
    >>> print(format_table([{"label": "CV2", "alpha": 0.43695}, {"label": "FCV", "alpha": 0.44158}], "resonances"))
    resonances
    label  alpha
    -----  -------
    CV2    0.43695
    FCV    0.44158
    """
    out = []
    if title:
        out.append(title)
    if not rows:
        out.append("(empty)")
        return "\n".join(out)
    first = next(r for r in rows if r is not None)
    cols = list(first)
    cells = [["..." for _ in cols] if r is None else [cell_text(r.get(c, "")) for c in cols] for r in rows]
    widths = [max(len(c), *(len(row[i]) for row in cells)) for i, c in enumerate(cols)]
    out.append("  ".join(c.ljust(w) for c, w in zip(cols, widths)).rstrip())
    out.append("  ".join("-" * w for w in widths))
    for row in cells:
        out.append("  ".join(v.ljust(w) for v, w in zip(row, widths)).rstrip())
    if footer:
        out.append(footer)
    return "\n".join(out)


# ------------------------------------------------------------------------------ frames
def numeric_cell(v):
    """(kind, float value, exact text or None) of one cell; kind in {"bool", "int", "real",
    "complex", "missing", None (not numeric)}."""
    if v is None or (isinstance(v, str) and v.strip() in ("", "-")):
        return "missing", math.nan, None
    if isinstance(v, (bool, np.bool_)):
        return "bool", bool(v), None
    if isinstance(v, (int, np.integer)):
        return "int", int(v), None
    if isinstance(v, (float, np.floating)):
        return "real", float(v), None
    if isinstance(v, Fraction):
        x = float(v)
        return "real", x, None if Fraction(x) == v else fraction_text(v, 30)
    if isinstance(v, mpmath.mpf):
        x = float(v)
        return "real", x, None if v.context.prec <= 53 else csv_text(v)
    if isinstance(v, flint.arb):
        return "real", float(v.mid()), csv_text(v)
    if isinstance(v, (complex, np.complexfloating, mpmath.mpc)):
        return "complex", complex(v), None
    if isinstance(v, str) and _NUM_RE.match(v):
        x = float(v)
        digits = len(re.sub(r"[^0-9]", "", re.sub(r"[eE].*$", "", v)).lstrip("0"))
        return "real", x, v.strip() if digits > 15 else None
    if isinstance(v, numbers.Real):
        return "real", float(v), None
    return None, None, None


@dataclass(frozen=True)
class _Column:
    """One column of records as numbers: its kind ("bool", "int", "real", "complex", or None for
    text), its values and the exact decimals of the values a float does not hold (None if none)."""

    name: str
    kind: str | None
    values: list
    exact: list | None


def _columns(rows: list[dict]) -> list[_Column]:
    """The columns of ``rows`` converted by the rule of :func:`numeric_records`."""
    out = []
    for c in rows[0]:
        vals = [r.get(c) for r in rows]
        parsed = [numeric_cell(v) for v in vals]
        kinds = {k for k, _, _ in parsed} - {"missing"}
        if None in kinds or not kinds:
            out.append(_Column(c, None, vals, None))
            continue
        complete = all(k != "missing" for k, _, _ in parsed)
        nums = [x for _, x, _ in parsed]
        if kinds == {"bool"} and complete:
            kind, nums = "bool", [bool(x) for x in nums]
        elif kinds == {"int"} and complete:
            kind, nums = "int", [int(x) for x in nums]
        elif "complex" in kinds:
            kind, nums = "complex", [complex(x) for x in nums]
        else:
            kind, nums = "real", [float(x) for x in nums]
        exact = [e for _, _, e in parsed]
        if any(e is not None for e in exact):
            exact = [e if e is not None else (csv_text(v) if v is not None else "") for e, v in zip(exact, vals)]
        else:
            exact = None
        out.append(_Column(c, kind, nums, exact))
    return out


def numeric_records(rows: list[dict]) -> list[dict]:
    """Records with numbers: the rule of every ``to_records()`` and ``to_frame()``.

    A column whose values are all numbers (or missing) becomes bool, int (both only when no
    value is missing), complex or float (NaN where missing); a value with more digits than a
    float holds (a Fraction that is no float, an mpf or a decimal text of more than 15 digits, an
    Arb ball) adds its exact decimal in a string column ``<name>_exact`` right after the column
    (every row: the float's own digits where it is exact).  Columns of text ("rigid", a status)
    are left alone.

    Examples
    --------
    >>> from fractions import Fraction
    >>> numeric_records([{"alpha": "0.461619874626563290177", "N": 2, "kind": "rigid"},
    ...                  {"alpha": Fraction(1, 2), "N": 0, "kind": "spring"}])
    ... # doctest: +NORMALIZE_WHITESPACE
    [{'alpha': 0.4616198746265633, 'alpha_exact': '0.461619874626563290177', 'N': 2, 'kind': 'rigid'},
     {'alpha': 0.5, 'alpha_exact': '0.5', 'N': 0, 'kind': 'spring'}]
    """
    if not rows:
        return []
    cols = _columns(rows)
    out = []
    for i in range(len(rows)):
        rec = {}
        for col in cols:
            rec[col.name] = col.values[i]
            if col.exact is not None:
                rec[f"{col.name}_exact"] = col.exact[i]
        out.append(rec)
    return out


_DTYPES = {"bool": bool, "int": "int64", "complex": "complex128", "real": "float64", None: object}


def records_to_frame(rows: list[dict]):
    """A pandas DataFrame of records with the columns of :func:`numeric_records` (see the module
    docstring)."""
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover
        raise ImportError("to_frame() needs pandas: pip install 'trackstab_exact[frames]'; "
                          "to_records() gives the same rows without it") from e
    if not rows:
        return pd.DataFrame()
    data = {}
    for col in _columns(rows):
        data[col.name] = pd.Series(col.values, dtype=_DTYPES[col.kind])
        if col.exact is not None:
            data[f"{col.name}_exact"] = pd.Series(col.exact, dtype=object)
    return pd.DataFrame(data)
