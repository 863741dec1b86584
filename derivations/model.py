"""Symbolic model of the beam on a three-layer viscoelastic foundation (SymPy).

This module is the single source of truth for every formula of the toolkit.  It
types the transformed operator of the paper once (Dimitrovová & Mazilu,
*Materials* 2024, 17, 279, Eqs. 24–33, with the signs restored from the PDEs
Eqs. 16–18; ``docs/errata.md`` lists the corrections) and the finite-beam matrices
of Eq. 67 once, and derives from them

* the moving-mass determinant ``d3(p; q, α)`` and minor ``d2`` (Eqs. 33–34),
  their q- and α-derivatives, and the cofactors of the sleeper and ballast
  deflections;
* the steady state ``d3st``, ``d2st`` (q = 0, Eqs. 50–57);
* the undamped steady state as a bivariate polynomial ``F(p̄, ᾱ)`` in
  ``p̄ = p²`` and ``ᾱ = α²`` (Sec. 3.3);
* the finite-beam matrices ``S(p)``, ``M`` and the modal cubic
  ``det(S(p) − ϖ² M)`` in ``ϖ²`` (Eqs. 67–68);
* the Green's-function operator coefficients ``h_0..h_8`` and ``r_0..r_4``
  (Eqs. 85–93, Appendix A), obtained from the same matrix by the substitution
  ``p = −iλ`` (λ = D_ξ), ``q = −i q̄`` (q̄ the Laplace variable).

Conventions
-----------
Fourier transform ``F(p) = ∫ F̃(ξ) e^{−ipξ} dξ``, so ``∂/∂ξ → ip``; time factor
``e^{iqτ}`` (``q̄ = iq``); ``s = q − αp``.  With these, every entry of the matrix
of Eq. 33 equals the corresponding entry of the operator ``L_{ξ,q̄}`` of Eq. 82
at ``λ = ip``, ``q̄ = iq`` — so ``d3(p; q) = H(λ = ip; q̄ = iq)`` exactly
(constant 1) and ``d2(p; q) = R(λ = ip; q̄ = iq)``.

Note on Eq. 25: the paper's text has "+4κb" in the (2,3) entry; Eq. 33 and
the PDE Eq. 17 have "+κb".  We follow the PDE (docs/errata.md, entry 6).
"""

from __future__ import annotations

import sympy as sp

# --------------------------------------------------------------------------
# Symbols.  All physical parameters are real; q and p may be complex.
# --------------------------------------------------------------------------
p, q = sp.symbols("p q")
lam, qbar = sp.symbols("lam qbar")
alpha = sp.Symbol("alpha")
pbar, abar, w2 = sp.symbols("pbar abar w2")
I = sp.Symbol("I")  # the imaginary unit, kept as a symbol so code stays generic

mu_s, mu_b, kappa_p, kappa_b, eta_s, eta_N, eta_p, eta_b, eta_f = sp.symbols(
    "mu_s mu_b kappa_p kappa_b eta_s eta_N eta_p eta_b eta_f", real=True
)
PARAMS = (mu_s, mu_b, kappa_p, kappa_b, eta_s, eta_N, eta_p, eta_b, eta_f)
PARAM_NAMES = tuple(str(s) for s in PARAMS)


def reduce_I(expr: sp.Expr) -> sp.Expr:
    """Expand and replace I**2 by −1 (I is a plain symbol here)."""
    expr = sp.expand(expr)
    poly = sp.Poly(expr, I)
    out = 0
    for (k,), c in poly.terms():
        out += c * [1, I, -1, -I][k % 4]
    return sp.expand(out)


# --------------------------------------------------------------------------
# Eq. 27–33: the transformed operator of the moving-mass problem
# --------------------------------------------------------------------------
def D_terms(p_=p, q_=q):
    """The six terms D1..D6 of Eqs. 27–32 (signs restored), ``s = q − αp``."""
    s = q_ - alpha * p_
    D1 = p_**4 - 4 * s**2 - 4 * eta_N * p_**2
    D2 = kappa_p + 2 * I * eta_p * s
    D3 = -mu_s * s**2
    D4 = kappa_b + 2 * I * eta_b * s
    D5 = -mu_b * s**2 + eta_s * p_**2
    D6 = 1 + 2 * I * eta_f * s
    return D1, D2, D3, D4, D5, D6


def operator_matrix(p_=p, q_=q) -> sp.Matrix:
    """The 3×3 matrix of Eq. 33 acting on (W, V, U)."""
    D1, D2, D3, D4, D5, D6 = D_terms(p_, q_)
    return sp.Matrix(
        [
            [D1 + 4 * D2, -4 * D2, 0],
            [-D2, D2 + D3 + D4, -D4],
            [0, -D4, D4 + D5 + D6],
        ]
    )


def finite_beam_matrices(p_=p):
    """S(p) and M of Eq. 67 (undamped free vibration, fixed coordinates)."""
    S = sp.Matrix(
        [
            [p_**4 - 4 * eta_N * p_**2 + 4 * kappa_p, -4 * kappa_p, 0],
            [-kappa_p, kappa_p + kappa_b, -kappa_b],
            [0, -kappa_b, kappa_b + 1 + eta_s * p_**2],
        ]
    )
    M = sp.diag(4, mu_s, mu_b)
    return S, M


def poly_coeffs(expr: sp.Expr, var: sp.Symbol, ascending: bool = True):
    """Coefficients of ``expr`` as a polynomial in ``var``, each expanded."""
    poly = sp.Poly(sp.expand(expr), var)
    coeffs = [sp.expand(c) for c in poly.all_coeffs()]  # descending
    return coeffs[::-1] if ascending else coeffs


def derive():
    """Build every symbolic object the toolkit uses.

    Returns
    -------
    dict
        name -> sympy object (lists of coefficients, matrices, tables).
    """
    A = operator_matrix()
    d3 = reduce_I(A.det(method="berkowitz"))
    d2 = reduce_I(A[1:, 1:].det(method="berkowitz"))
    # cofactors of the first row: solution for a load in row 1 only is
    # (W, V, U) = (C11, C12, C13) / d3 × load  (A is not symmetric).
    C12 = reduce_I(-(A[1, 0] * A[2, 2] - A[1, 2] * A[2, 0]))
    C13 = reduce_I(A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0])

    out = {}
    out["d3"] = poly_coeffs(d3, p)
    out["d2"] = poly_coeffs(d2, p)
    out["d3_dq"] = poly_coeffs(sp.diff(d3, q), p)
    out["d2_dq"] = poly_coeffs(sp.diff(d2, q), p)
    out["d3_dalpha"] = poly_coeffs(sp.diff(d3, alpha), p)
    out["d2_dalpha"] = poly_coeffs(sp.diff(d2, alpha), p)
    out["nV"] = poly_coeffs(C12, p)
    out["nU"] = poly_coeffs(C13, p)

    # Steady state (q = 0), Eqs. 50–57.
    d3st = sp.expand(d3.subs(q, 0))
    d2st = sp.expand(d2.subs(q, 0))
    out["d3st"] = poly_coeffs(d3st, p)
    out["d2st"] = poly_coeffs(d2st, p)
    out["nVst"] = poly_coeffs(C12.subs(q, 0), p)
    out["nUst"] = poly_coeffs(C13.subs(q, 0), p)

    # Undamped steady state as F(p̄, ᾱ): table F[j][k] of p̄^j ᾱ^k.
    und = {eta_p: 0, eta_b: 0, eta_f: 0}
    F = sp.expand(d3st.subs(und))
    assert not F.has(I)
    Fpa = sp.Poly(sp.expand(F.subs(alpha, sp.sqrt(abar)).subs(p, sp.sqrt(pbar))), pbar, abar)
    table = [[sp.Integer(0)] * 4 for _ in range(5)]
    for (j, k), c in Fpa.terms():
        table[j][k] = sp.expand(c)
    out["F_undamped"] = table

    # Finite beam (Eq. 67) and the modal cubic (Eq. 68) in w2 = ϖ².
    S, M = finite_beam_matrices()
    out["S"] = S
    out["M"] = M
    cubic = sp.expand((S - w2 * M).det(method="berkowitz"))
    out["modal_cubic"] = poly_coeffs(cubic, w2)
    out["modal_cubic_dp"] = poly_coeffs(sp.diff(cubic, p), w2)

    # Green's-function operator (Eqs. 82–93): λ = ip, q̄ = iq, i.e.
    # p = −iλ, q = −i q̄.  H(λ) = Σ h_j λ^{8−j}, R(λ) = Σ r_j λ^{4−j}.
    sub = {p: -I * lam, q: -I * qbar}
    H = reduce_I(d3.subs(sub, simultaneous=True))
    R = reduce_I(d2.subs(sub, simultaneous=True))
    assert not H.has(I) and not R.has(I), "H and R must be real operators"
    out["h"] = poly_coeffs(H, lam, ascending=False)
    out["r"] = poly_coeffs(R, lam, ascending=False)
    return out


if __name__ == "__main__":  # pragma: no cover - manual inspection
    res = derive()
    for k, v in res.items():
        print(k, v if not isinstance(v, list) else len(v))
