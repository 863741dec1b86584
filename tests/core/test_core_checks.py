"""core.checks: one rule per argument kind, one-line messages naming the argument."""

from fractions import Fraction

import numpy as np
import pytest

from trackstab_exact import BucklingError, TrackParams
from trackstab_exact.core.checks import DIGITS_CAP, check_alpha, check_digits, positive
from trackstab_exact.guards import check_params

BUCKLED = TrackParams.preset("case4").with_(eta_N="0.3")


@pytest.mark.parametrize("good", [1, 30, np.int64(12), DIGITS_CAP])
def test_digits_accepted(good):
    assert check_digits(good) == int(good) and type(check_digits(good)) is int


@pytest.mark.parametrize("bad", [0, -1, DIGITS_CAP + 1, True, 15.0, 2.5, "30", None, np.float64(3)])
def test_digits_refused(bad):
    with pytest.raises(ValueError, match=r"^digits must be an integer between 1 and 5000, got "):
        check_digits(bad)


def test_digits_none_where_allowed():
    assert check_digits(None, allow_none=True) is None
    with pytest.raises(ValueError, match="or None"):
        check_digits(0, allow_none=True)


def test_params():
    P = TrackParams.preset("case1")
    assert check_params(P) is P
    with pytest.raises(ValueError, match=r"^params must be a TrackParams, got dict$"):
        check_params({"mu_s": 1})
    with pytest.raises(BucklingError, match="buckling"):
        check_params(BUCKLED)
    assert check_params(BUCKLED, stable=False) is BUCKLED


def test_positive_and_alpha():
    assert positive("0.25", "a") == Fraction(1, 4)
    for bad in (0, -1, "-0.5"):
        with pytest.raises(ValueError, match=r"^q_max must be > 0, got "):
            positive(bad, "q_max")
    with pytest.raises(ValueError, match="q_max must be finite"):
        positive(float("nan"), "q_max")
    assert check_alpha("0.5", maximum=20) == Fraction(1, 2)
    with pytest.raises(ValueError, match=r"^alpha must be > 0"):
        check_alpha(0)
    with pytest.raises(ValueError, match=r"^alpha = 25 is above the supported α ≤ 20 of X; use Y$"):
        check_alpha(25, maximum=20, where="X", hint="use Y")
