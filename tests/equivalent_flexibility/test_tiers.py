"""The ladder of K's tiers: one loop for the single point and the array call, each tier asked
only for what the tier below left, the counts consistent with the tiers the results report,
and the table in docs/precision.md the one the code holds."""

from __future__ import annotations

from pathlib import Path
import re

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

from trackstab_exact import TrackParams, flexibility, flexibility_point
from trackstab_exact.core.precision import HAVE_LONGDOUBLE
from trackstab_exact.equivalent_flexibility import tiers
from trackstab_exact.equivalent_flexibility.tiers import BALL, FLOAT64, LADDER, Rung, clear_tier_counts, climb, tier_counts

DOC = Path(__file__).resolve().parents[2] / "docs" / "precision.md"


def _asked(name):
    return tier_counts()[(name, "asked")]


def _answered(name):
    return tier_counts()[(name, "answered")]


def test_docs_show_the_ladder_of_the_code():
    text = DOC.read_text(encoding="utf-8")
    shown = re.search(r"<!-- tiers -->\n(.*?)\n<!-- /tiers -->", text, re.S)
    assert shown is not None and shown.group(1) == tiers.ladder_table()


def test_ladder_rises():
    levels = [t.level for t in LADDER]
    assert levels == sorted(levels) and LADDER[0] is FLOAT64 and LADDER[-1] is BALL
    assert len({t.name for t in LADDER}) == len(LADDER)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, 50), min_size=0, max_size=40),
       st.lists(st.integers(1, 5), min_size=1, max_size=4))
def test_climb_gives_each_rung_what_is_left(items, moduli):
    """Each rung answers the items divisible by its modulus; the last answers all: every item
    is answered exactly once, by the first rung that can, and the counts add up."""
    clear_tier_counts()
    seen = []

    def rung(m):
        def run(xs):
            seen.append(list(xs))
            return [x for x in xs if x % m]
        return run

    rungs = [Rung(LADDER[min(i, 2)], rung(m)) for i, m in enumerate(moduli)]
    rungs.append(Rung(BALL, lambda xs: seen.append(list(xs)) or []))
    assert climb(rungs, list(items), len) == []
    expect = list(items)
    for xs, m in zip(seen, moduli + [1]):
        assert xs == expect and xs  # a rung sees exactly what is left, and never nothing
        expect = [x for x in xs if x % m]
    assert sum(_answered(t.name) for t in LADDER) == len(items)


def test_climb_asks_whether_a_tier_applies_only_when_something_is_left():
    """A rung's ``applies`` (which may prepare the tier, e.g. compile it) is not called once
    nothing is left, and a rung that does not apply is neither run nor counted."""
    clear_tier_counts()
    asked = []

    def applies(xs):
        asked.append(list(xs))
        return False

    never = Rung(LADDER[1], lambda xs: pytest.fail("a rung that does not apply ran"), applies)
    assert climb([Rung(FLOAT64, lambda xs: []), never, Rung(BALL, lambda xs: [])], [1, 2], len) == []
    assert asked == [] and _asked(LADDER[1].name) == 0
    assert climb([Rung(FLOAT64, lambda xs: xs[1:]), never, Rung(BALL, lambda xs: [])], [1, 2], len) == []
    assert asked == [[2]] and _asked(LADDER[1].name) == 0 and _answered("ball") == 1


P4 = TrackParams.preset("case4").with_damping("1e-4")


@pytest.mark.parametrize("kw, level", [({}, 1), ({"rtol": 1e-15}, 2), ({"min_tier": 3}, 3),
                                       ({"rtol": 1e-12, "xi": 0.1}, 2), ({"rtol": 1e-17, "xi": 0.1}, 3)])
def test_point_path_counts_its_tiers(kw, level):
    clear_tier_counts()
    v = flexibility_point(P4, 0.4517, 0.05, **kw)
    assert v.tier == level
    answered = [t for t in LADDER if _answered(t.name)]
    assert len(answered) == 1 and answered[0].level == level
    # every tier below the one that answered was asked once and failed; none above was asked
    for t in LADDER:
        if t.level > level:
            assert _asked(t.name) == 0
    assert _asked("float64") == (0 if kw.get("min_tier") == 3 else 1)
    assert _asked("ball") == int(level == 3)


def test_point_path_does_not_prepare_tier_two_when_tier_one_answers():
    clear_tier_counts()
    assert flexibility_point(P4, 0.4517, 0.05).tier == 1
    assert set(k[0] for k, n in tier_counts().items() if n) == {"float64"}


@pytest.mark.parametrize("rtol", [1e-10, 1e-14, 1e-17])
def test_array_path_counts_agree_with_the_tiers_it_reports(rtol):
    rng = np.random.default_rng(3)
    P = TrackParams.preset("case1").with_damping("1e-8")
    a = rng.uniform(0.05, 1.5, 120)
    q = 10 ** rng.uniform(-4, 0.5, 120)
    clear_tier_counts()
    _K, info = flexibility(P, a, q, 0.2, rtol=rtol, return_info=True)
    t = np.bincount(info.tier, minlength=4)
    assert _asked("float64") == a.size and _answered("float64") == t[1]
    assert _answered("longdouble") == t[2] and _answered("ball") == t[3] == _asked("ball")
    if HAVE_LONGDOUBLE:
        assert _asked("longdouble") == a.size - t[1]
    assert np.array_equal(info.fallback, info.tier == 3)
    assert np.all(info.rel_error <= rtol)
