"""The per-α coefficient tables of the model (integer numerators over one denominator) against
the same sums written out in Fractions: exact lists equal, float arrays correctly rounded, in
both bases (powers of p and of x = p − q/α)."""

from __future__ import annotations

from fractions import Fraction
import math

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest

import trackstab_exact as ts
from trackstab_exact.equivalent_flexibility.model import POLY_NAMES, model_for

MODELS = [model_for(ts.TrackParams.preset(c).with_damping(d)) for c, d in
          (("case4", "1e-6"), ("case1", "1e-10"), ("case3", "1e-2"))]

alphas = st.builds(lambda n, d: Fraction(n, d), st.integers(-5 * 10 ** 12, 5 * 10 ** 12),
                   st.sampled_from([1, 7, 100, 997, 10 ** 6, 10 ** 12])).filter(lambda a: a != 0)


def _fraction_coefficients(model, name, alpha):
    """c[k][iq] = Σ_ja T[k, iq, ja] α^ja as complex pairs of Fractions, from the fmpq tables."""
    out = []
    for row in model.tables[name]:
        nq = 1 + max((int(iq) for (iq, _ja) in row), default=-1)
        cs = [[Fraction(0), Fraction(0)] for _ in range(nq)]
        for (iq, ja), (re, im) in row.items():
            iq, w = int(iq), alpha ** int(ja)
            cs[iq][0] += Fraction(int(re.p), int(re.q)) * w
            cs[iq][1] += Fraction(int(im.p), int(im.q)) * w
        out.append(cs)
    return out


def _shifted(cs, alpha):
    """S_j(q) = Σ_{k ≥ j} C(k, j) (q/α)^(k−j) c_k(q), written out."""
    n = len(cs) - 1
    S = [dict() for _ in range(n + 1)]
    for k, row in enumerate(cs):
        for i, (re, im) in enumerate(row):
            for j in range(k + 1):
                w = math.comb(k, j) * alpha ** (j - k)
                cell = S[j].setdefault(i + k - j, [Fraction(0), Fraction(0)])
                cell[0] += re * w
                cell[1] += im * w
    return [[d.get(t, [Fraction(0), Fraction(0)]) for t in range(1 + max(d, default=-1))] for d in S]


def _trimmed(cs):
    out = []
    for row in cs:
        row = list(row)
        while row and row[-1][0] == 0 and row[-1][1] == 0:
            row.pop()
        out.append(row)
    return out


def _check(exact, floats, ref):
    ref = _trimmed(ref)
    assert [[(Fraction(int(a.p), int(a.q)), Fraction(int(b.p), int(b.q))) for a, b in row]
            for row in exact] == [[(a, b) for a, b in row] for row in ref]
    nq = max([len(r) for r in ref] + [1])
    assert floats.shape == (len(ref), nq) and floats.dtype == np.complex128
    for k, row in enumerate(ref):
        for i in range(nq):
            re, im = row[i] if i < len(row) else (Fraction(0), Fraction(0))
            z = complex(floats[k, i])
            assert (z.real, z.imag) == (float(re), float(im))  # float(Fraction) is correctly rounded
            assert math.copysign(1, z.real) == 1 or re < 0  # no −0.0


@pytest.mark.parametrize("model", MODELS, ids=["case4", "case1", "case3"])
@given(alpha=alphas, name=st.sampled_from(POLY_NAMES + ("d3_deta",)))
@settings(max_examples=25, deadline=None)
def test_alpha_tables_exact_and_correctly_rounded(model, alpha, name):
    ref = _fraction_coefficients(model, name, alpha)
    _check(model.alpha_polys(name, alpha), model.alpha_polys_float(name, alpha), ref)
    _check(model.shifted_polys(name, alpha), model.shifted_polys_float(name, alpha), _shifted(ref, alpha))
    top = max((k for k, row in enumerate(_trimmed(ref)) if row), default=-1)
    assert model.alpha_numerators(name, alpha).degree() == top
