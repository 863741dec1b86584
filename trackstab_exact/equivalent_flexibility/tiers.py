"""The ladder of K's tiers (Eq. 37 by residues): which arithmetic evaluates K, the rule that
accepts its value, what one point costs, and the one loop that climbs it.

Both float-mode paths walk this ladder: :func:`~trackstab_exact.equivalent_flexibility.point.
flexibility_point` with one point and :func:`~trackstab_exact.equivalent_flexibility.float_batch.
flexibility_float` with the rows of a batch.  Each path gives :func:`climb` its rungs (a tier
and the step that runs it on what the rungs below left over); a tier answers for a point only
where its error estimate is at most ``rtol``, so the points a tier cannot answer go one rung up
and the last rung, ball arithmetic, answers every point it is given (or raises).

>>> [t.name for t in LADDER]
['float64', 'double-double', 'longdouble', 'ball']
>>> [t.level for t in LADDER]
[1, 2, 2, 3]
>>> print(ladder_table().splitlines()[0])
| level | tier | arithmetic | accepted when | cost per point |
"""

from __future__ import annotations

from collections import Counter
import dataclasses
from typing import Callable, Iterable

from trackstab_exact.core.caches import register


@dataclasses.dataclass(frozen=True)
class Tier:
    """One tier of K: its level (the number in ``FlexibilityPoint.tier`` and
    ``FlexibilityInfo.tier``), its arithmetic, the rule that accepts its value, its cost per
    point (CPU time, Case 4 at damping 1e-4, measured by ``bench_tiers`` in
    ``bench/bench_flexibility.py``) and where it is written."""

    level: int
    name: str
    arithmetic: str
    error_rule: str
    cost: str
    where: str


#: the a-posteriori rule shared by the float tiers (``error_formulas.py``)
_FLOAT_RULE = ("root error bounds err, each pole's side decided (distance to the real axis ≥ 4 err), "
               "separation ≥ 50 err, residue "
               "and derivative errors of error_formulas.py at the tier's unit roundoff: "
               "estimate ≤ rtol")

FLOAT64 = Tier(1, "float64", "IEEE double: numpy, compiled at ξ = 0 (numba)", _FLOAT_RULE,
               "≈ 9 µs a point in an array call at one α (17–22 µs at mixed α); ≈ 0.2 ms a call "
               "alone at ξ = 0, ≈ 0.9 ms at ξ ≠ 0",
               "float_batch.py, point.py, point_kernel.py")
DOUBLE_DOUBLE = Tier(2, "double-double", "compiled double-double (ξ = 0, one point, from the "
                     "float64 poles)", _FLOAT_RULE + " (ε = 2⁻⁹⁶ per complex operation)",
                     "≈ 0.1 ms a call on top of tier 1", "point_kernel_dd.py")
LONGDOUBLE = Tier(2, "longdouble", "numpy long double (64-bit mantissa on x86), seeded by the "
                  "float64 poles", _FLOAT_RULE, "≈ 1 ms a call on top of tier 1 (ξ ≠ 0)",
                  "float_batch.py, point.py")
BALL = Tier(3, "ball", "python-flint acb at digits(rtol) = max(4, ⌈−log₁₀ rtol⌉ + 3) digits, "
            "precision raised until reached", "certified: the ball's radius; refuses at the "
            "precision cap", "≈ 1.6 ms a point at a new α, at 13 and at 20 digits",
            "ball.py")

#: the tiers from the cheapest up; level 2 is double-double at ξ = 0 with numba, longdouble
#: otherwise
LADDER = (FLOAT64, DOUBLE_DOUBLE, LONGDOUBLE, BALL)

#: the tallies :func:`climb` keeps, per tier name: [asked, answered] (a list each: one dict
#: lookup a rung, for a loop that runs once per value of K on the single-point path)
_TALLY = {t.name: [0, 0] for t in LADDER}


def tier_counts() -> Counter:
    """How often each tier was asked and how often it answered since the last clear:
    ``tier_counts()[("float64", "asked")]`` counts the points (or rows) given to tier 1,
    ``tier_counts()[("float64", "answered")]`` those it answered."""
    return Counter({(name, what): v[i] for name, v in _TALLY.items()
                    for i, what in enumerate(("asked", "answered"))})


def clear_tier_counts() -> None:
    """Set every tally of :func:`tier_counts` to 0."""
    for v in _TALLY.values():
        v[0] = v[1] = 0


register("equivalent_flexibility.tiers: tier counters", clear_tier_counts)


@dataclasses.dataclass(slots=True)
class Rung:
    """A tier and the step that runs it: ``run(pending)`` evaluates what is pending and returns
    what is still pending; ``applies(pending)``, if given, says whether the tier is taken for
    it at all (else the rung is passed over, uncounted)."""

    tier: Tier
    run: Callable[[object], object]
    applies: Callable[[object], bool] | None = None


def climb(rungs: Iterable[Rung], pending, size: Callable[[object], int]):
    """Walk ``rungs`` from the first up, each on what the rungs below left over, until nothing
    is pending (``size(pending)`` counts its points); returns what is left (nothing, when the
    last rung answers everything).  A rung's ``applies`` is asked only when something is left
    for it (so a tier that must be prepared, e.g. compiled, is prepared only when needed).

    >>> half = Rung(FLOAT64, lambda xs: [x for x in xs if x % 2])
    >>> rest = Rung(BALL, lambda xs: [])
    >>> climb([half, rest], [1, 2, 3, 4], len)
    []
    """
    n = size(pending)
    for rung in rungs:
        if not n:
            break
        if rung.applies is not None and not rung.applies(pending):
            continue
        pending = rung.run(pending)
        left = size(pending)
        tally = _TALLY[rung.tier.name]
        tally[0] += n
        tally[1] += n - left
        n = left
    return pending


def ladder_table() -> str:
    """The ladder as a markdown table (the one in docs/precision.md)."""
    rows = ["| level | tier | arithmetic | accepted when | cost per point |",
            "|---|---|---|---|---|"]
    rows += [f"| {t.level} | {t.name} | {t.arithmetic} | {t.error_rule} | {t.cost} |" for t in LADDER]
    return "\n".join(rows)
