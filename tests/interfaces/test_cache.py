from fractions import Fraction

from trackstab_exact import TrackParams
from trackstab_exact.cache import cached_call

CALLS = []


def _work(P, alpha, digits=15, progress=False):
    CALLS.append((P, alpha, digits))
    return (P.mu_s * alpha, digits)


def test_cache_hits_and_keys(tmp_path):
    P = TrackParams.preset("case4")
    a = cached_call(_work, P, Fraction(1, 3), digits=20, directory=tmp_path)
    b = cached_call(_work, P, Fraction(1, 3), digits=20, progress=True, directory=tmp_path)
    assert a == b == (P.mu_s / 3, 20)
    assert len(CALLS) == 1  # progress does not enter the key
    cached_call(_work, P, Fraction(1, 3), digits=30, directory=tmp_path)  # precision is keyed
    cached_call(_work, P.with_damping("1e-6"), Fraction(1, 3), digits=20, directory=tmp_path)
    assert len(CALLS) == 3
    cached_call(_work, P, Fraction(1, 3), digits=20, directory=tmp_path, use_cache=False)
    assert len(CALLS) == 4
