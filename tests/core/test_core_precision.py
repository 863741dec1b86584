"""core.precision: the digits→bits rule, the cap, workprec and the one escalation helper."""

import flint
import pytest
from hypothesis import given
from hypothesis import strategies as st

import trackstab_exact as ts
from trackstab_exact import TrackParams
from trackstab_exact.core.precision import (PRECISION_CAP, PrecisionCapReached, PrecisionNotReached, bits_for_digits,
                                            escalate, precision_cap, workprec)


@given(st.integers(1, 5000))
def test_bits_for_digits_covers_the_digits(d):
    b = bits_for_digits(d)
    assert 2 ** (b - 16) >= 10 ** d > 2 ** (b - 17)   # ⌈d log2 10⌉ + 16 guard bits, no more


def test_cap_rule():
    assert PRECISION_CAP == 8192
    assert precision_cap(None) == precision_cap(15) == precision_cap(64) == 8192
    assert precision_cap(65) == 64 * 65 + 4096
    assert precision_cap(5000) > 4 * bits_for_digits(5000)


def test_workprec_restores_even_on_error():
    old = flint.ctx.prec
    with pytest.raises(ZeroDivisionError):
        with workprec(333):
            assert flint.ctx.prec == 333
            1 / 0
    assert flint.ctx.prec == old


def _recording(decides_at, hint=None):
    seen = []

    def attempt(bits):
        assert flint.ctx.prec == bits          # runs inside workprec(bits)
        seen.append(bits)
        if bits < decides_at:
            raise PrecisionNotReached(bits=hint, reason="undecided sign")
        return ("ok", bits)
    return attempt, seen


def test_escalate_doubles_until_decided():
    attempt, seen = _recording(500)
    old = flint.ctx.prec
    assert escalate(attempt, 10, start_bits=100) == ("ok", 800)
    assert seen == [100, 200, 400, 800]
    assert flint.ctx.prec == old


def test_escalate_default_start_and_factor():
    attempt, seen = _recording(0)
    escalate(attempt, 30)
    assert seen == [bits_for_digits(30) + 16]
    attempt, seen = _recording(1000)
    escalate(attempt, 10, start_bits=100, factor=4)
    assert seen == [100, 400, 1600]


def test_escalate_follows_the_hint_and_stops_at_the_cap():
    attempt, seen = _recording(3000, hint=2500)
    escalate(attempt, 10, start_bits=100)
    assert seen == [100, 2500, 5000]
    attempt, seen = _recording(10 ** 9)
    with pytest.raises(PrecisionCapReached) as e:
        escalate(attempt, 20, start_bits=1000, cap=3000, what="demo", hint="raise maxprec")
    assert seen == [1000, 2000, 3000]           # the cap itself is tried, once
    err = e.value
    assert isinstance(err, ValueError) and err.cap == 3000 and err.digits == 20
    assert str(err) == "demo: could not reach 20 digits within maxprec=3000 bits (undecided sign); raise maxprec"


def test_escalate_without_digits_needs_a_start():
    with pytest.raises(ValueError, match="start_bits"):
        escalate(lambda b: b, None)
    assert escalate(lambda b: b, None, start_bits=64) == 64


def test_other_exceptions_pass_through():
    def attempt(bits):
        raise KeyError("not a precision question")
    with pytest.raises(KeyError):
        escalate(attempt, 10)


def test_critical_velocities_cap_keywords():
    P = TrackParams.preset("case2")
    a = ts.critical_velocities(P, 20)
    assert ts.critical_velocities(P, 20, maxprec=4096).alphas == a.alphas
    assert ts.critical_velocities(P, 20, max_prec=4096).alphas == a.alphas
    with pytest.raises(ValueError, match="not both"):
        ts.critical_velocities(P, 20, max_prec=4096, maxprec=8192)
    with pytest.raises(PrecisionCapReached, match=r"critical_velocities: could not reach 200 digits within maxprec=100"):
        ts.critical_velocities(P, 200, max_prec=100)
    with pytest.raises(RuntimeError):           # what it raised before, still caught as such
        ts.critical_velocities(P, 200, max_prec=100)
