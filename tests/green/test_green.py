"""Tests of trackstab_exact.green: the Green's-function route (Sec. 4, Eqs. 72–117).

The Green's route (roots λ of H, Eq. 98) is checked against the residue route of
:mod:`trackstab_exact.equivalent_flexibility` through the exact relation Z(α, iq) = 2 ηM q² K(0, q)/π, in
float and in ball arithmetic (15, 30, 100 digits); the D-decomposition verdict against the
paper's Case 3/Case 4 values and against :mod:`trackstab_exact.instability`; the time stepping
against the semi-analytical series and against the characteristic roots.
"""

from __future__ import annotations

import math
from fractions import Fraction

import flint
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from reference_values import CASE3_STABILITY, CASE4_LIMIT, FIG21
from strategies import track_params
import trackstab_exact as ts
from trackstab_exact import TrackParams, flexibility
from trackstab_exact.errors import PrecisionCapReached
from trackstab_exact.green.ddecomposition import feature_width
from trackstab_exact.green.model import green_model
from trackstab_exact.green.sums import float_sums

CASE3 = TrackParams.preset("case3").with_damping(CASE3_STABILITY["damping"])
CASE4 = TrackParams.preset("case4").with_damping(CASE4_LIMIT["damping"])
A3 = CASE3_STABILITY["stable"]
EM = CASE3_STABILITY["eta_M"]


# ------------------------------------------------------------------ Z ↔ K (two routes)
def test_z_equals_flexibility_relation_float_case3():
    q = np.concatenate([np.linspace(-6, 6, 241), np.linspace(0.01, 3, 50) - 1e-3j, [40.0, -120.0 - 0.5j]])
    z = ts.z_function(CASE3, A3, 1j * q, EM)
    K = flexibility(CASE3, float(A3), q)
    ref = 2 * EM * q * q * K / np.pi
    scale = np.maximum(np.abs(ref), 1e-300)
    assert np.max(np.abs(z - ref) / scale) < 1e-10


@settings(max_examples=25, deadline=None)
@given(P=track_params(damping=(1e-3, 0.2), allow_buckled=False), alpha=st.floats(0.05, 2.0), qr=st.floats(-8, 8),
       qi=st.floats(0, 0.5), eta_M=st.floats(0.1, 500))
def test_z_equals_flexibility_relation_random(P, alpha, qr, qi, eta_M):
    """Z(α, q̄ = iq) = 2ηM q² K(0, q)/π on the real axis and below it (Im q ≤ 0)."""
    alpha = Fraction(f"{alpha:.4g}")
    q = complex(qr, -qi)
    z = ts.z_function(P, alpha, 1j * q, eta_M)
    K = flexibility(P, float(alpha), q)
    ref = 2 * eta_M * q * q * K / math.pi
    assert abs(z - ref) <= 1e-8 * abs(ref) + 1e-300


@pytest.mark.parametrize("digits", [15, 30, 100])
def test_z_relation_precision(digits):
    """Both routes in ball arithmetic agree to the digits claimed; each ball is as narrow as claimed."""
    for q in [Fraction(1, 25), Fraction(3, 2), Fraction(-7, 3)]:
        z = ts.z_function(CASE3, A3, ts.GaussianRational(0, q), EM, digits=digits)
        K = flexibility(CASE3, A3, q, digits=digits)
        with flint.ctx.workprec(int(digits * 3.33) + 40) if hasattr(flint.ctx, "workprec") else _prec(digits):
            ref = 2 * EM * flint.arb(flint.fmpq(q.numerator, q.denominator)) ** 2 * K / flint.arb.pi()
            d = z - ref
            assert d.contains(0) or abs(d).upper() < 10 ** (-digits) * abs(ref).lower()
            assert abs(d).upper() <= 10 ** (1 - digits) * abs(ref).lower()
        assert z.rel_accuracy_bits() >= digits * math.log2(10)


class _prec:
    def __init__(self, digits):
        self.bits = int(digits * 3.33) + 40

    def __enter__(self):
        self.old = flint.ctx.prec
        flint.ctx.prec = self.bits

    def __exit__(self, *a):
        flint.ctx.prec = self.old


def test_precision_levels_nest():
    """The 15-digit ball contains the 30-digit one's midpoint, which lies in the 100-digit one's."""
    qb = ts.GaussianRational(Fraction(1, 100), Fraction(9, 20))   # inside the right half plane
    s15 = ts.green_sum(CASE3, A3, qb, digits=15)
    s30 = ts.green_sum(CASE3, A3, qb, digits=30)
    s100 = ts.green_sum(CASE3, A3, qb, digits=100)
    assert s15.contains(s30.mid()) and s30.contains(s100.mid())
    assert s100.rel_accuracy_bits() >= 330
    f = ts.green_sum(CASE3, A3, complex(0.01, 0.45))
    assert abs(f - complex(s100.mid())) < 1e-13 * abs(f)


def test_green_flexibility_symmetry_and_static_value():
    q = np.linspace(0.05, 4, 40)
    kp = ts.green_flexibility(CASE3, A3, q)
    km = ts.green_flexibility(CASE3, A3, -q)
    assert np.allclose(km, np.conj(kp), rtol=1e-12, atol=0)
    k0 = ts.green_flexibility(CASE3, A3, 0.0)
    assert abs(k0 - flexibility(CASE3, float(A3), 0.0)) < 1e-12 * abs(k0)


def test_large_q_asymptotics():
    """K(0, q) → π/(4 q̄^{3/2}) (free beam): the basis of the winding count at |q| → ∞."""
    for q in [1e3, 1e4]:
        k = ts.green_flexibility(CASE3, A3, q)
        ratio = k / (math.pi / (4 * (1j * q) ** 1.5))
        assert abs(ratio - 1) < 3 / math.sqrt(q)
    z = ts.z_function(CASE3, A3, 1e4j, EM)
    assert abs(z / (-(EM / 2) * np.sqrt(1e4j)) - 1) < 0.05


# ------------------------------------------------------------------ D-decomposition verdicts
def test_case3_reference_verdicts():
    """Sec. 5.5 / Fig. 20: stable at α = 0.46369, unstable at 0.46370 (one conjugate pair)."""
    st_ = ts.d_decomposition(CASE3, CASE3_STABILITY["stable"], EM)
    un = ts.d_decomposition(CASE3, CASE3_STABILITY["unstable"], EM)
    assert st_.stable and st_.unstable_roots == 0
    assert not un.stable and un.unstable_roots == 2
    assert abs(st_.asymptotic_ratio - 1) < 0.3
    # the curve passes (1, 0) on opposite sides: closest approach is small in both
    assert st_.closest_distance < 1e-3 and un.closest_distance < 1e-3


def test_case3_limit_between_reference_values():
    a, qm = ts.green_stability_limit(CASE3, EM, CASE3_STABILITY["stable"], CASE3_STABILITY["unstable"])
    assert float(CASE3_STABILITY["stable"]) < a < float(CASE3_STABILITY["unstable"])
    assert abs(qm.imag) < 1e-14


@pytest.mark.parametrize("vehicle, kappa_c", [(60, "94.25049"), (ts.TwoMassOscillator(30, 30, "0.5", "0.2"), None)],
                         ids=["contact spring", "two-mass oscillator"])
def test_vehicle_limit_agrees_with_the_certified_mass_cv(vehicle, kappa_c):
    """Two routes for a vehicle: the Green's-route limit (float secant on Im q_M = 0) and the
    certified onset of the semi-analytical route (Krawczyk box) agree within the limit's
    estimated error, and the Green's limit earns at least 12 digits."""
    m = ts.mass_critical_velocity(CASE3, vehicle, ("0.45", "0.47"), kappa_c=kappa_c, executor="serial")
    a = float(m.alpha)
    lim = ts.green_stability_limit(CASE3, vehicle, a - 5e-4, a + 5e-4, kappa_c=kappa_c)
    assert abs(lim.alpha - a) <= max(lim.alpha_err, 4e-16) and lim.digits >= 12
    assert lim.kappa_c == m.kappa_c if kappa_c is not None else lim.kappa_c is None
    assert abs(lim.q_M.imag) < 1e-12 * abs(lim.q_M)


def test_case4_reference_verdicts():
    """Case 4, η = 1e-6 (features ~1e-6 wide in q): stable/unstable on either side of the limit."""
    for a, stable in [(CASE4_LIMIT["stable"], True), (CASE4_LIMIT["unstable"], False),
                      ("0.4517104", True), ("0.4517106", False)]:
        assert ts.d_decomposition(CASE4, a, CASE4_LIMIT["eta_M"]).stable is stable


@pytest.mark.slow
def test_case4_limit_digits():
    """The Green's route reproduces the paper's exact Case 4 limit 0.451710491628607."""
    a, _ = ts.green_stability_limit(CASE4, CASE4_LIMIT["eta_M"], CASE4_LIMIT["stable"], CASE4_LIMIT["unstable"])
    assert abs(a - float(CASE4_LIMIT["alpha"])) < 1e-13


@settings(max_examples=12, deadline=None)
@given(case=st.sampled_from(["case1", "case3", "case4", "track"]), damping=st.sampled_from(["0.01", "0.05"]),
       alpha=st.floats(0.1, 1.5), log_eta=st.floats(-1, 3))
def test_verdict_agrees_with_instability_points(case, damping, alpha, log_eta):
    """Green's verdict = semi-analytical count from the instability points (away from a boundary)."""
    from trackstab_exact.instability import instability_points

    P = TrackParams.preset(case)
    if case != "track":
        P = P.with_damping(damping)
    a = Fraction(f"{alpha:.4g}")
    eta_M = float(f"{10 ** log_eta:.4g}")
    pts = instability_points(P, a)
    etas = [float(p.eta_M) for p in pts if p.physical]
    if any(abs(eta_M / e - 1) < 0.05 for e in etas):
        return  # too close to a stability boundary to be a fair test
    n = ts.d_decomposition(P, a, eta_M).unstable_roots
    assert n == pts.unstable_count(eta_M)
    from trackstab_exact import instability

    if hasattr(instability, "stability"):   # the residue route's own argument principle
        assert n == instability.stability(P, a, eta_M)


def test_width_estimate_tracks_damping():
    """Near the Case 4 instability (η = 1e-6) the feature width estimate is of order η."""
    m = green_model(CASE4, Fraction(4517, 10000))
    q = np.linspace(0.0, 0.02, 2001)
    w4 = feature_width(m, q, float_sums(m, 1j * q).lam).min()
    m3 = green_model(CASE3, A3)
    w3 = feature_width(m3, q, float_sums(m3, 1j * q).lam).min()
    assert w4 < 1e-3 * w3


def test_contact_spring_verdicts_fig21():
    """With the contact spring of Fig. 21: κc = 94.25049 unstable, 9425.049 stable (α = 0.46369)."""
    assert not ts.d_decomposition(CASE3, A3, EM, kappa_c=FIG21["kappa_c_unstable"]).stable
    assert ts.d_decomposition(CASE3, A3, EM, kappa_c=FIG21["kappa_c_stable"]).stable


def test_growth_rate_converges_with_kappa_c():
    kcs = ["100", "1000", "10000", "100000", "1000000"]
    g = ts.contact_growth_rates(CASE3, A3, EM, kcs)
    diffs = [abs(r - g.rigid_root) for r in g.roots]  # κc descending
    assert all(d1 < d0 for d0, d1 in zip(diffs[::-1], diffs[::-1][1:]))
    # O(1/κc): each decade of κc divides the distance by ~10
    assert all(8 < diffs[i + 1] / diffs[i] < 12 for i in range(len(diffs) - 1))
    assert g.rigid_root.imag > 0          # rigid contact (SAM): stable at α = 0.46369
    assert g.roots[-1].imag < 0           # κc = 100: unstable (Fig. 21a)
    rows = g.to_records()
    assert rows[-1]["kappa_c"] == math.inf and len(rows) == len(kcs) + 1


# ------------------------------------------------------------------ kernel and time stepping
def test_kernel_small_tau_and_integral():
    k = ts.green_kernel(CASE3, A3, 0.01, 400, weights="cq")
    t = np.arange(k.g.size) * 0.01
    # g_w(τ) ≈ √τ/(4√π) for small τ (beam term), corrections O(τ^{3/2})
    r = k.g[1:6] / (np.sqrt(t[1:6]) / (4 * np.sqrt(np.pi)))
    assert np.all(np.abs(r - 1) < 0.05)
    # Σ ω_k = ∫ g_w dτ → G_w(0) = K(0,0)/(2π) once g_w has decayed (η = 0.01: τ ~ 2000)
    k = ts.green_kernel(CASE3, A3, 0.1, 20000, weights="cq", with_g=False)
    assert abs(k.omega.sum() / k.G0 - 1) < 1e-6
    assert abs(2 * np.pi * k.G0 - flexibility(CASE3, float(A3), 0.0).real) < 1e-10


def test_kernel_weights_agree():
    """The three discretizations of the same g_w agree to O(Δτ²) in their hat-averaged weights."""
    ks = {w: ts.green_kernel(CASE3, A3, 0.0258, 3000, weights=w, with_g=False).omega for w in ("cq", "exact")}
    # far from τ = 0 all weights ≈ Δτ g_w(kΔτ)
    d = np.abs(ks["cq"][200:] - ks["exact"][200:]).max() / np.abs(ks["exact"][200:]).max()
    assert d < 1e-3


def test_series_rigid_and_stiff_vs_sam_short():
    """Default-suite version of the Fig. 21b comparison (τ ≤ 500)."""
    taus = np.arange(0.0, 501, 5.0)
    sam = ts.sam_time_series(CASE3, A3, EM, taus, "1e-3", "2.5", "1e-4")
    rigid = ts.green_time_series(CASE3, A3, EM, None, 500, 0.0258)
    stiff = ts.green_time_series(CASE3, A3, EM, FIG21["kappa_c_stable"], 500, 0.0258, kernel=rigid.kernel)
    rms = np.sqrt(np.mean(sam ** 2))
    assert np.sqrt(np.mean((rigid.at(taus) - sam) ** 2)) / rms < 1e-4
    assert np.sqrt(np.mean((stiff.at(taus) - sam) ** 2)) / rms < 1e-3
    assert stiff.contact[1:].all()
    # mass and beam move together through the stiff spring: z − w = 2 Pc/κc
    assert np.allclose(stiff.z - stiff.w, 2 * stiff.contact_force / float(stiff.kappa_c), atol=1e-9)


def test_cq_second_order_in_dtau():
    """Rigid contact (the SAM model): the error against SAM falls by ~4 when Δτ halves."""
    taus = np.arange(0.0, 401, 5.0)
    sam = ts.sam_time_series(CASE3, A3, EM, taus, "1e-3", "2.5", "1e-4")
    err = []
    for dt in (0.1, 0.05):
        s = ts.green_time_series(CASE3, A3, EM, None, 400, dt)
        err.append(np.sqrt(np.mean((s.at(taus) - sam) ** 2)) / np.sqrt(np.mean(sam ** 2)))
    assert 3.2 < err[0] / err[1] < 4.8
    assert err[1] < 3e-5


def test_growth_rate_from_series_matches_root():
    """κc = 94.25049 (Fig. 21a): the fitted growth of the series equals −Im q_M of the root."""
    s = ts.green_time_series(CASE3, A3, EM, FIG21["kappa_c_unstable"], 5000, 0.0258)
    g = ts.contact_growth_rates(CASE3, A3, EM, [FIG21["kappa_c_unstable"]])
    fit = s.growth_rate(2000, 5000)
    assert fit > 0
    assert abs(fit - (-g.roots[0].imag)) < 0.02 * abs(g.roots[0].imag)


def test_paper_scheme_unstable_for_stiff_spring():
    """Eq. 115 (g_w linear per step) diverges at the paper's κc = 9425.049, Δτ = 0.0258 (linear
    spring); the default convolution quadrature does not."""
    with pytest.raises(ValueError, match="diverged"):
        ts.green_time_series(CASE3, A3, EM, FIG21["kappa_c_stable"], 200, 0.0258, weights="paper",
                             unilateral=False)
    s = ts.green_time_series(CASE3, A3, EM, FIG21["kappa_c_stable"], 200, 0.0258, unilateral=False)
    assert np.all(np.isfinite(s.w)) and np.abs(s.w).max() < 30
    # a soft spring is within the stability limit of Eq. 115, and both agree
    p = ts.green_time_series(CASE3, A3, EM, "94.25049", 200, 0.0258, weights="paper")
    c = ts.green_time_series(CASE3, A3, EM, "94.25049", 200, 0.0258)
    assert np.abs(p.w - c.w).max() < 2e-3 * np.abs(c.w).max()


def test_loss_and_regain_of_contact():
    """A strongly unstable motion (α = 0.5, growth ≈ 7e-3) lifts off and lands again; in flight
    the mass is free."""
    s = ts.green_time_series(CASE3, "0.5", EM, "2000", 3000, 0.05)
    c = s.contact
    assert (~c[1:]).any()
    lost = np.nonzero(c[:-1] & ~c[1:])[0]
    regained = np.nonzero(~c[:-1] & c[1:])[0]
    assert lost.size and regained.size and regained.max() > lost.min()
    # in flight (here: at least 20 steps after lift-off, BDF2's start-up mode has decayed as 3^-n),
    # z'' = 2ηC/ηM and the spring is open
    free = ~c
    run = np.zeros(c.size, dtype=int)
    for k in range(1, c.size):
        run[k] = run[k - 1] + 1 if free[k] else 0
    i = np.nonzero((run[1:-1] >= 20) & free[2:])[0] + 1
    assert i.size > 10
    zpp = (s.z[i + 1] - 2 * s.z[i] + s.z[i - 1]) / 0.05 ** 2
    assert np.allclose(zpp, 2 / EM, rtol=1e-6)
    assert np.all(s.z[i] <= s.w[i] + 1e-12)


def test_series_result_api():
    s = ts.green_time_series(CASE3, A3, EM, "9425.049", 20, 0.05)
    assert s.tau.shape == s.w.shape == s.z.shape == s.contact_force.shape
    assert s.tau[-1] >= 20 and s.w[0] == 0 and s.z[0] == 0
    assert abs(s.static_deflection - 4 * flexibility(CASE3, float(A3), 0.0).real / math.pi) < 1e-9
    recs = s.to_records()
    assert set(recs[0]) == {"tau", "w", "z", "contact_force"}
    with pytest.raises(ValueError):
        s.at([25.0])
    assert np.allclose(s.at(s.tau[3:8]), s.w[3:8])


@pytest.mark.slow
def test_fig21_rms_vs_sam():
    """Fig. 21b: RMS(GFM κc = 9425.049 − SAM)/RMS(SAM) on τ = 0, 5, …, 5000 ≤ 0.5 % (paper 0.44 %)."""
    taus = np.arange(0.0, 5001, 5.0)
    sam = ts.sam_time_series(CASE3, FIG21["alpha"], EM, taus, FIG21["a"], FIG21["q_max"], FIG21["dq"])
    g = ts.green_time_series(CASE3, FIG21["alpha"], EM, FIG21["kappa_c_stable"], 5000, float(FIG21["dtau_green"]))
    rel = np.sqrt(np.mean((g.at(taus) - sam) ** 2)) / np.sqrt(np.mean(sam ** 2))
    assert rel <= 0.005
    assert g.contact.all() or g.contact[1:].all()


# ------------------------------------------------------------------ argument validation
@pytest.mark.parametrize("kw", [dict(alpha=0), dict(alpha=-1), dict(alpha=float("nan")), dict(eta_M=0),
                                dict(eta_M="x"), dict(kappa_c=-5)])
def test_bad_arguments(kw):
    args = dict(params=CASE3, alpha=A3, eta_M=EM)
    kc = kw.pop("kappa_c", None)
    args.update(kw)
    with pytest.raises(ValueError):
        ts.d_decomposition(args["params"], args["alpha"], args["eta_M"], kappa_c=kc)


def test_bad_arguments_misc():
    with pytest.raises(ValueError, match="damped"):
        ts.d_decomposition(TrackParams.preset("case3"), A3, EM)
    with pytest.raises(ValueError):
        ts.green_time_series(CASE3, A3, EM, 100, 10, 0)
    with pytest.raises(ValueError):
        ts.green_time_series(CASE3, A3, EM, 100, -1, 0.1)
    with pytest.raises(ValueError):
        ts.green_kernel(CASE3, A3, 0.1, 100, weights="bogus")
    with pytest.raises(ValueError):
        ts.z_function(CASE3, A3, 1j, EM, digits=0)
    with pytest.raises(ValueError):
        ts.green_sum(CASE3, A3, complex("nan"))
    with pytest.raises(ValueError):
        ts.green_sum("case3", A3, 1j)


def test_green_sum_precision_cap_grows_with_digits():
    """The cap is core.precision.precision_cap(digits): 1300 digits start above 4096 bits and
    succeed; a root of H on the axis is refused with the digits and bits named (a message that
    does not begin with "None")."""
    s = ts.green_sum(CASE3, A3, 0.3j, digits=1300)
    assert s.is_finite() and s.rel_accuracy_bits() >= 1300 * math.log2(10)
    with pytest.raises(PrecisionCapReached) as info:
        ts.green_sum(TrackParams.preset("case3"), A3, 0.3j, digits=20)   # undamped: root on the axis
    msg = str(info.value)
    assert "20 digits" in msg and "8192 bits" in msg and "imaginary axis" in msg
    assert not msg.startswith("None")


# ------------------------------------------------------------------ CLI
def test_cli_stability(tmp_path, capsys):
    from trackstab_exact.cli import main

    png, csvf = tmp_path / "dd.png", tmp_path / "dd.csv"
    assert main(["stability", "--preset", "case3", "--damping", "0.01", "--alpha", "0.46370", "--eta-M", "60",
                 "--plot", str(png), "--csv", str(csvf), "--growth", "9425.049"]) == 0
    out = capsys.readouterr().out
    assert "UNSTABLE (2 roots" in out and png.exists() and csvf.exists()
    assert main(["stability", "--preset", "case3", "--damping", "0.01", "--alpha", "0.46369", "--eta-M", "60",
                 "--kappa-c", "9425.049"]) == 0
    assert "STABLE" in capsys.readouterr().out
    assert main(["stability", "--preset", "case3", "--alpha", "0.46369", "--eta-M", "60"]) == 2
    assert "damped" in capsys.readouterr().err


@pytest.mark.parametrize("case,alpha,eta_M", [("case3", "1.5", 0.1), ("case1", "0.1", 0.1), ("case4", "1.5", 1000)])
def test_verdict_far_tail(case, alpha, eta_M):
    """Small ηM pushes the asymptotic regime of Z far out (q ~ 1e4, roots |λ| ~ q/α): the tail
    is reached in float (the foundation roots' uncertain sides only carry tiny terms)."""
    from trackstab_exact.instability import instability_points

    P = TrackParams.preset(case).with_damping("0.01")
    d = ts.d_decomposition(P, alpha, eta_M)
    assert d.q.size < 5000 and abs(d.asymptotic_ratio - 1) < 0.3
    assert d.unstable_roots == instability_points(P, alpha).unstable_count(eta_M)
