"""The mass critical velocity on random tracks: complete, and the same when the search's chunks
are halved (where the chunks end decides which counts are made and where the traces start)."""

from __future__ import annotations

from fractions import Fraction

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import trackstab_exact as ts


@pytest.mark.slow
@settings(max_examples=6, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(case=st.sampled_from(["case1", "case2", "case3", "case4"]),
       log_kp=st.floats(-2.0, -0.53), log_kb=st.floats(0.0, 1.0),
       damping=st.sampled_from(["1e-3", "1e-4"]), log_eta=st.floats(0.7, 2.5))
def test_the_mass_cv_of_a_random_track_is_complete_and_the_same_in_half_chunks(case, log_kp, log_kb,
                                                                               damping, log_eta):
    P = ts.TrackParams.preset(case).with_damping(damping).with_(
        kappa_p=Fraction(round(10 ** log_kp, 4)).limit_denominator(10 ** 4),
        kappa_b=Fraction(round(10 ** log_kb, 3)).limit_denominator(10 ** 3))
    eta = Fraction(round(10 ** log_eta, 1)).limit_denominator(10)
    whole = ts.mass_critical_velocity(P, eta, digits=12, executor="serial")
    ts.clear_caches()
    halves = ts.mass_critical_velocity(P, eta, digits=12, executor="serial", chunk="0.05")
    assert whole.complete and halves.complete
    assert abs(whole.alpha - halves.alpha) <= whole.alpha_err + halves.alpha_err
    assert whole.unstable_components == halves.unstable_components
