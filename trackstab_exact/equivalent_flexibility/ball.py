"""K in ball arithmetic (python-flint arb/acb): certified pole enclosures (Krawczyk / Newton on
balls), the radiation side of real poles, residue sums, precision raised until the requested
digits hold; flexibility_box (enclosures over a box)."""

from __future__ import annotations

from fractions import Fraction
import dataclasses
import math

from flint import acb
from flint import acb_poly
from flint import arb
import numpy as np

from trackstab_exact.core.numbers import GaussianRational
from trackstab_exact.core.numbers import fraction_to_fmpq as _fmpq

from trackstab_exact.guards import check_params
from .args import exact_complex, exact_real
from trackstab_exact.core.caches import memoized
from trackstab_exact.core.precision import bits_for_digits, escalate, workprec
from trackstab_exact.errors import PoleOnRealAxisError, PrecisionNotReached
from .float_discs import PoleSeeds, valid_seeds
from .float_roots import companion_roots
from .model import Model, model_for
from .values import FLEXIBILITY_STATS

#: advice appended to the error at the precision cap
CAP_HINT = "the result is zero to within its enclosure, or the input is ill-posed at this precision"


def _exact_eval(cs, q: GaussianRational) -> GaussianRational:
    """Exact value of Σ (re + i im) q^j for a list of (re, im) fmpq pairs."""
    acc = GaussianRational(0)
    for re, im in reversed(cs):
        acc = acc * q + GaussianRational(Fraction(int(re.p), int(re.q)), Fraction(int(im.p), int(im.q)))
    return acc


def acb_from_gauss(g: GaussianRational):
    return acb(arb(_fmpq(g.re)), arb(_fmpq(g.im)))


def acb_ok(x, bits) -> bool:
    return x.is_finite() and x.rel_accuracy_bits() >= bits


def _rad(x):
    """An upper bound (arb) of the half-width of an acb box (max of real and imaginary radius)."""
    r1, r2 = x.real.rad(), x.imag.rad()
    return r1 if r1 >= r2 else r2


def _krawczyk(den: acb_poly, dden: acb_poly, m, rho_start, rho_max=None, tries: int = 10, Y=None):
    """Certify a root near the exact point ``m``: the smallest box B = m ± ρ (ρ from ``rho_start``
    growing ×16) with K(B) = m − Y den(m) + (1 − Y den'(B))(B − m) ⊂ B, Y ≈ 1/den'(m).

    K(B) ⊂ B proves that z ↦ z − Y den(z) maps B into itself (for z ∈ B, den(z) − den(m) ∈
    (z − m)·hull den'(B) and the box enclosure of den'(B) is convex), hence a root in B (Brouwer);
    (Uniqueness is not needed: deg pairwise disjoint such balls hold all the roots, one each.)
    ``Y``: an exact approximation of 1/den'(m) to use (any value is valid; the box is then
    contracted only if it is close).  Returns the ball K(B) or None.
    """
    if Y is None:
        d = dden(m)
        if d.contains(0):
            return None
        Y = acb((1 / d).mid())
    Yf = Y * den(m)
    centre = m - Yf
    shift = abs(Yf).upper()
    rho = rho_start if rho_start > shift else 2 * shift  # B must hold the centre m − Y den(m)
    for _ in range(tries):
        if rho_max is not None and rho > rho_max:
            return None
        B = m + acb(arb(0, rho), arb(0, rho))
        Kb = centre + (1 - Y * dden(B)) * (B - m)
        if B.contains(Kb):
            return Kb
        rho = rho * 16
    return None


#: below this the stopping rule of :func:`_newton_point` is kept in arb (floats would underflow)
_FLOAT_FLOOR = arb(2) ** -900


@memoized("equivalent_flexibility.ball: rounding floors by precision", maxsize=64)
def _floor_rel(prec: int):
    """2^(8 − prec): the relative size of a Newton step at the rounding level of ``prec`` bits."""
    return arb(2) ** (8 - prec)


def _step_and_limit(step, m, floor_rel, rel):
    """The Newton step and its stopping limit ``floor_rel``·|m| as floats where both are finite
    normal numbers (``rel``: ``floor_rel`` as a float, 0 where it underflows), else as arbs."""
    if rel > 0:
        s, lim = float(step), rel * abs(complex(m))
        if 0 < lim < math.inf and s < math.inf:
            return s, lim
    return step, floor_rel * abs(m).upper()


def _newton_point(den: acb_poly, dden: acb_poly, z, floor_rel, max_iter: int = 12):
    """Point Newton iterations from ``z`` (acb, exact); returns (m, error guess as arb) or None.

    Stops when the step is below ``floor_rel``·|m|, when the quadratic-convergence prediction of
    the next step (s_k³/s_{k−1}²) is, or when the steps stop shrinking (by 10 % a step: the
    rounding level; next to a near-double root, where Newton starts linearly, steps shrink by a
    factor of about 2 until they reach the roots' distance, then quadratically).  The
    returned error guess only seeds the Krawczyk radius; nothing relies on it being rigorous
    (the stopping rule is evaluated in floats where they hold the numbers).
    """
    m = z
    prev = None
    step = None
    rel = float(floor_rel) if floor_rel > _FLOAT_FLOOR else 0.0
    for _ in range(max_iter):
        d = dden(m)
        if d.contains(0):
            return None
        dm = den(m) / d
        step = abs(dm).upper()
        m = acb((m - dm).mid())
        s, lim = _step_and_limit(step, m, floor_rel, rel)
        if s <= lim:
            return m, step
        if prev is not None:
            if not s < 0.9 * prev:
                return m, step
            if prev > 0:
                pred = s * (s / prev) * (s / prev)
                if pred <= lim:
                    return m, arb(max(pred, lim))
        prev = s
    return m, step


def _disjoint(balls) -> bool:
    n = len(balls)
    for i in range(n):
        for j in range(i + 1, n):
            if balls[i].overlaps(balls[j]):
                return False
    return True


def _float_seeds(den: acb_poly):
    """Double-precision approximations of the roots of ``den`` (from the midpoints) or None."""
    c = [complex(x.mid()) for x in den.coeffs()]
    n = len(c) - 1
    if n < 1 or c[-1] == 0 or not all(math.isfinite(v.real) and math.isfinite(v.imag) for v in c):
        return None
    C = np.array(c, dtype=complex)[None, :]
    with np.errstate(all="ignore"):
        R = companion_roots(C)[0]
    if not np.all(np.isfinite(R)):
        return None
    return R


def _refine_within(den: acb_poly, dden: acb_poly, box, prec: int):
    """A small certified ball of the single root in ``box`` (Newton from its midpoint, Krawczyk
    with growing radius, accepted only inside ``box``); ``box`` itself if that fails."""
    floor_rel = _floor_rel(prec)
    res = _newton_point(den, dden, acb(box.mid()), floor_rel, max_iter=60)
    if res is None:
        return box
    m, step = res
    if not box.contains(m):
        return box
    rho = max(8 * step, floor_rel * abs(m).upper())
    if rho == 0:
        rho = arb(2) ** (-prec)
    r0 = _rad(box)
    for _ in range(12):
        if not rho < r0:
            break
        ball = _krawczyk(den, dden, m, rho, tries=1)
        if ball is not None and box.contains(ball):
            return ball
        rho = rho * 16
    return box


def _flint_isolate(den: acb_poly, prec: int):
    """python-flint isolation (acb_poly.roots; internal precision up to 16·prec)."""
    try:
        return den.roots(maxprec=16 * prec)
    except ValueError:
        raise PrecisionNotReached() from None


def _real_root_proved(balls, i) -> bool:
    """For a real polynomial: the hull H of ball i and its mirror image meets no other ball ⇒ H
    holds exactly one root r, and conj(r) ∈ H ⇒ r is real."""
    b = balls[i]
    H = acb(b.real, arb(0, abs(b.imag).upper()))
    return all(not H.overlaps(o) for j, o in enumerate(balls) if j != i)


def _newton_disc(den: acb_poly, dden: acb_poly, z, n: int):
    """The box around the Newton inclusion disc |w − z| ≤ n |den(z)/den'(z)| of the exact point
    ``z`` (it holds a root), or None if den' may vanish there."""
    d = dden(z)
    if d.contains(0):
        return None
    r = n * abs(den(z) / d).upper()
    return z + acb(arb(0, r), arb(0, r))


def _newton_disc_balls(den: acb_poly, dden: acb_poly, mids):
    """Inclusion discs for all roots from approximations ``mids`` (exact acb points).

    Since den'/den(z) = Σ_k 1/(z − p_k), some root lies within n |den(z)/den'(z)| of any z (n the
    degree) — the bound Arb's acb_poly_validate_roots uses.  If the n discs around the n points
    are pairwise disjoint, each holds exactly one root (n disjoint discs, each with a root, and n
    roots).  Returns boxes around the discs, or None if two overlap or den' may vanish.
    """
    n = len(mids)
    if n != den.degree():
        return None
    out = []
    for z in mids:
        b = _newton_disc(den, dden, z, n)
        if b is None:
            return None
        out.append(b)
    if not _disjoint(out):
        return None
    return out


def _float_disc_balls(den: acb_poly, dden: acb_poly, seeds: PoleSeeds, prec: int, want: int):
    """Root balls from proved float discs (``seeds.r``, :mod:`.float_discs`: n pairwise disjoint
    discs, one root each).  A disc on the side not summed becomes its box.  A disc across the
    real axis first gets the Newton disc of its own point with |den(z)| bounded in balls and
    |den'(z)| from below by the float bound ``seeds.d_low``, kept when it lies inside the float
    disc (so it holds that disc's root) on the side not summed.  The others, on the side
    ``want`` or still undecided, are refined (:func:`_chord_krawczyk`, else point Newton and the
    ball Newton disc) and accepted when the ball lies inside the float disc.
    Returns (balls, sides: ±1 where the float disc or the kept ball decides it, None for a
    refined ball to decide), or None if a refinement is not accepted (the caller then proves
    all discs in ball arithmetic)."""
    n = len(seeds.z)
    if n != den.degree():
        return None
    balls, sides = [], []
    for z, r, glo, d in zip(seeds.z.tolist(), seeds.r.tolist(), seeds.d_low.tolist(), seeds.d.tolist()):
        up, down = z.imag > r, z.imag < -r
        if (up and want < 0) or (down and want > 0):
            balls.append(acb(arb(z.real, r), arb(z.imag, r)))
            sides.append(-want)
            continue
        zc = acb(z)
        fz = den(zc)
        if not (up or down):
            # the Newton disc at z with |den(z)| in balls: inside the float disc, on one side?
            fu = float(abs(fz).upper())
            rho = n * fu / glo * _INFLATE
            if _TINY <= fu and rho < r and (z.imag > rho if want < 0 else z.imag < -rho):
                balls.append(acb(arb(z.real, rho), arb(z.imag, rho)))
                sides.append(-want)
                continue
        b = _chord_krawczyk(den, dden, zc, fz, 1 / d, prec)
        if b is None or not abs(b - zc) < r:
            b = _newton_disc(den, dden, _newton_mid(den, dden, zc, prec), n)
        if b is None or not abs(b - zc) < r:
            return None
        balls.append(b)
        sides.append(want if up or down else None)
    return balls, sides


#: 1 + 8u: covers the roundings of the float Newton radius n·|den(z)|/|den'(z)| (two float
#: conversions rounded to nearest, a product and a quotient, each ≤ u; |den(z)| ≥ _TINY, so
#: its conversion is relative)
_INFLATE = 1 + 2.0 ** -50
_TINY = 1e-280


def _chord_krawczyk(den: acb_poly, dden: acb_poly, z, fz, y: complex, prec: int):
    """A small certified ball of the root near the float seed ``z`` (exact acb; ``fz`` = den(z)
    in balls): chord steps m ← m − Y den(m) with the fixed Y = ``y`` ≈ 1/den'(z) (a float
    approximation: any value is valid, a close one contracts by about its relative error) until
    the predicted error, contracted once more by Krawczyk (assumed by at least 2⁻⁴⁰), is at the
    rounding level 2^(8−prec)·|m|; then Krawczyk at m with that Y from 4× the predicted error,
    growing ×16 at most three times.  None if it does not contract (or prec ≥ 1000)."""
    if not (math.isfinite(y.real) and math.isfinite(y.imag)) or y == 0 or prec >= 1000:
        return None
    Y = acb(y)
    m, f = z, fz
    size = abs(complex(z))
    need = 2.0 ** (8 - prec) * size
    prev = None
    for _ in range(1 + prec // 40):
        dm = Y * f
        m = acb((m - dm).mid())
        step = abs(complex(dm))
        if not (0 < size < math.inf and step < math.inf):
            return None
        pred = step * max(step / size, step / prev if prev else 0.0)
        if pred * 2.0 ** -40 <= need or pred == 0:
            break
        prev = step
        f = den(m)
    return _krawczyk(den, dden, m, arb(max(4 * pred, need)), tries=4, Y=Y)


def _newton_mid(den: acb_poly, dden: acb_poly, z, prec: int):
    """Point Newton refinement of an exact approximation ``z`` to about the working precision
    (returns the new exact midpoint; never used as a proof).  Up to 60 steps: from a float seed
    of a near-double pole (accurate to about √ε) the steps first only halve."""
    res = _newton_point(den, dden, z, _floor_rel(prec), max_iter=60)
    return z if res is None else res[0]


def _seeded_balls(den: acb_poly, dden: acb_poly, zs, prec: int, want: int):
    """Ball Newton discs of all roots from float seeds ``zs``: point Newton first on the seeds of
    the side ``want``, then on those whose side the discs leave open or put on that side; None
    if the discs overlap."""
    n = len(zs)
    mids = [acb(z) for z in zs]
    refined = [False] * n
    for i, z in enumerate(zs):
        if (z.imag > 0) == (want > 0) and z.imag != 0:
            mids[i] = _newton_mid(den, dden, mids[i], prec)
            refined[i] = True
    balls = _newton_disc_balls(den, dden, mids)
    for _ in range(3):
        if balls is None:
            break
        todo = [i for i, b in enumerate(balls) if not refined[i] and (
            not (b.imag > 0 or b.imag < 0) or (b.imag > 0) == (want > 0))]
        if not todo:
            break
        for i in todo:
            mids[i] = _newton_mid(den, dden, mids[i], prec)
            refined[i] = True
        balls = _newton_disc_balls(den, dden, mids)
    return balls


def _axis_side(balls, i, dden: acb_poly, prec: int, maxprec: int, *, real_poly: bool,
               radiation: bool, direction_poly):
    """The side (±1) of root ball ``i``, which straddles the real axis: proved real for a real
    polynomial (:func:`_real_root_proved`), then, or at ``maxprec``, the radiation rule (sign of
    Im dp/dη = −∂_η den/∂_p den); :class:`PrecisionNotReached` while more precision may decide,
    :class:`PoleOnRealAxisError` when none can."""
    b = balls[i]
    is_real = real_poly and _real_root_proved(balls, i)
    if not is_real and prec < maxprec:
        raise PrecisionNotReached()
    where = complex(b.mid())
    if not radiation:
        if is_real:
            raise PoleOnRealAxisError(
                f"a pole of the integrand lies on the real p-axis (p = {where.real:.15g}); the model "
                "is undamped at real q. Pass radiation=True for the limit of vanishing positive "
                "damping, or give damping.")
        raise PoleOnRealAxisError(
            f"cannot decide the side of the pole p ≈ {where:.15g} relative to the real axis at "
            f"{prec} bits (|Im p| below the enclosure); pass radiation=True for the limit of "
            "vanishing positive damping, or raise maxprec.")
    v = -direction_poly(b) / dden(b)
    if v.imag > 0:
        return 1
    if v.imag < 0:
        return -1
    if prec < maxprec:
        raise PrecisionNotReached()
    raise PoleOnRealAxisError(
        f"the pole p ≈ {where:.15g} lies on the real axis and its first-order damping shift "
        "Im dp/dη is not decided: the radiation limit is undetermined at first order")


def roots_and_sides(den: acb_poly, prec: int, maxprec: int, seeds, *, want: int, real_poly: bool,
                     radiation: bool, direction_poly=None):
    """Certified root balls of ``den`` and their sides (+1 upper, −1 lower half plane).

    Seeds with proved float discs (:class:`~.float_discs.PoleSeeds` from
    :func:`~.float_discs.pole_seeds`) give the roots not summed directly (the boxes of their
    discs); the others are proved in balls inside their discs (:func:`_float_disc_balls`).
    Otherwise float seeds (given, or numpy companion eigenvalues) are refined by point Newton
    steps where it matters — roots on the side ``want`` (whose residues are summed) and roots
    whose side the first enclosure leaves open — and all roots are enclosed together by Newton
    inclusion discs (:func:`_newton_disc_balls`); if those overlap, python-flint isolation plus Krawczyk
    refinement is used instead.  A ball straddling the real axis: for a real polynomial
    it is proved real (:func:`_real_root_proved`); then, or at ``maxprec``, the radiation rule
    decides (sign of Im dp/dη = −∂_η den/∂_p den) or :class:`PoleOnRealAxisError` is raised;
    otherwise the precision is raised.
    """
    dden = den.derivative()
    n = den.degree()
    balls = known = None
    if isinstance(seeds, PoleSeeds) and seeds.r is not None and len(seeds) == n:
        res = _float_disc_balls(den, dden, seeds, prec, want)
        if res is not None:
            balls, known = res
            FLEXIBILITY_STATS.float_disc_points += 1
    if balls is None:
        if not valid_seeds(seeds, n):
            seeds = _float_seeds(den)
        if valid_seeds(seeds, n):
            balls = _seeded_balls(den, dden, [complex(z) for z in seeds], prec, want)
    if balls is None:
        balls = [_refine_within(den, dden, b, prec) for b in _flint_isolate(den, prec)]
    sides = []
    for i, b in enumerate(balls):
        if known is not None and known[i] is not None:
            sides.append(known[i])
            continue
        im = b.imag
        if im > 0:
            sides.append(1)
        elif im < 0:
            sides.append(-1)
        else:
            sides.append(_axis_side(balls, i, dden, prec, maxprec, real_poly=real_poly,
                                    radiation=radiation, direction_poly=direction_poly))
    return balls, sides, dden


def _exact_degree(polys, q: GaussianRational) -> int:
    """Exact p-degree of a coefficient list of q-polynomials at the exact point q."""
    k = len(polys) - 1
    while k >= 0:
        cs = polys[k]
        if cs and (len(cs) == 1 or _exact_eval(cs, q) != GaussianRational(0)):
            return k
        k -= 1
    return -1


def _eval_qpolys(qpolys, qa, n=None):
    """acb_poly in p whose coefficients are the q-polynomials evaluated at the ball ``qa``."""
    if n is not None:
        qpolys = qpolys[: n + 1]
    zero = acb(0)
    return acb_poly([zero if c is None else (c if isinstance(c, acb) else c(qa)) for c in qpolys])


def flexibility_balls(model: Model, alpha: Fraction, q: GaussianRational, xi: Fraction,
                           digits: int, derivative, radiation: bool, maxprec: int, seeds=None):
    """K (and derivatives) at one exact (α, q) as acb balls with ``digits`` correct digits."""
    FLEXIBILITY_STATS.precision_calls += 1
    want_q = derivative in (True, "both")
    want_a = derivative == "both"
    params = model.params
    real_poly = params.undamped and q.im == 0
    deg = _exact_degree(model.alpha_polys("d3", alpha), q)
    if deg < 1:
        raise ValueError(f"d3 has degree {deg} in p at alpha={alpha}, q={q}: K is not defined")
    d2p = model.alpha_polys("d2", alpha)
    if len(d2p) - 1 > deg - 2:
        ndeg = _exact_degree(d2p, q)
        if ndeg > deg - 2 and not (xi != 0 and ndeg <= deg - 1):
            raise ValueError(f"deg d2 = {ndeg} > deg d3 - 2 = {deg - 2}: the integral does not converge")
    seed_box = [seeds]
    names = [n for n, flag in (("dq", want_q), ("dalpha", want_a)) if flag]

    def attempt(prec, bits):
        qa = acb_from_gauss(q)

        def pcoeffs(name, n=None):
            return _eval_qpolys(model.alpha_polys_acb(name, alpha, prec), qa, n)

        polys = BallPolys(pcoeffs("d3", deg), pcoeffs("d2"),
                           [(pcoeffs("d3_" + n, deg), pcoeffs("d2_" + n)) for n in names],
                           pcoeffs("d3_deta", deg) if radiation else None)
        out, seed_box[0] = ball_residues(polys, xi, prec, maxprec, seed_box[0], bits,
                                          real_poly=real_poly, radiation=radiation)
        return out[0] if len(out) == 1 else tuple(out)

    bits = bits_for_digits(digits)
    return escalate(lambda prec: attempt(prec, bits), digits, start_bits=bits + 32, cap=maxprec,
                    hint=CAP_HINT)


@dataclasses.dataclass
class BallPolys:
    """The acb polynomials in p of one evaluation: den = d3, num = d2, (∂d3, ∂d2) pairs of the
    parameter derivatives wanted, and the damping direction of d3 (radiation rule) or None."""

    den: acb_poly
    num: acb_poly
    extras: list
    deta: object = None


def ball_residues(polys: BallPolys, xi, prec, maxprec, seeds, bits, *, real_poly=False,
                   radiation=False):
    """[K, ∂K…] by residues in ball arithmetic from the polynomials of one evaluation (exact
    coefficients, or balls covering a box of (α, q)); ``bits`` = None accepts any finite
    enclosure (box mode), else :class:`PrecisionNotReached` until the relative accuracy is ``bits``.
    Returns (values, the root balls: their midpoints seed a retry)."""
    den, num = polys.den, polys.num
    close_up = xi >= 0
    xa = arb(_fmpq(xi)) if xi != 0 else None
    if den.coeffs()[-1].contains(0):
        raise PrecisionNotReached()
    want = 1 if close_up else -1
    roots, sides, dden = roots_and_sides(den, prec, maxprec, seeds, want=want, real_poly=real_poly,
                                          radiation=radiation, direction_poly=polys.deta)
    two_pi_i = acb(0, 2) * arb.pi()
    sgn = two_pi_i if close_up else -two_pi_i

    def accurate(x):
        if bits is None:
            if not x.is_finite():
                raise PrecisionNotReached()
        elif not acb_ok(x, bits):
            raise PrecisionNotReached(prec + max(32, bits - max(x.rel_accuracy_bits(), 0)))
        return x

    K = acb(0)
    terms = []
    for p, s_ in zip(roots, sides):
        if s_ != want:
            continue
        e = (acb(0, 1) * p * xa).exp() if xa is not None else None
        D1 = dden(p)
        N0 = num(p)
        r = N0 / D1
        terms.append((p, e, D1, N0, r))
        K += r if e is None else r * e
    out = [accurate(sgn * K)]
    if polys.extras:
        ddden = dden.derivative()
        dnum = num.derivative()
    for Dv, Nv in polys.extras:
        dDv = Dv.derivative()
        G = acb(0)
        for p, e, D1, N0, r in terms:
            dp = -Dv(p) / D1
            g = (Nv(p) + dnum(p) * dp) / D1 - N0 * (dDv(p) + ddden(p) * dp) / (D1 * D1)
            if e is not None:
                g = (g + r * acb(0, 1) * xa * dp) * e
            G += g
        out.append(accurate(sgn * G))
    return out, roots


def flexibility_box(params, alpha, q, *, prec=128):
    """Enclosures of K(0, q), ∂K/∂q, ∂K/∂α valid for EVERY (α, q) in a box (ball arithmetic).

    ``alpha`` is an ``arb`` ball (real) and ``q`` an ``acb`` ball (or exact numbers); the
    coefficients of d3, d2 and their derivatives are evaluated on the box from the dense exact
    tables, so each coefficient ball covers its values over the box, and the pole enclosures
    (Newton inclusion discs / Krawczyk) hold for every polynomial of the family.  This is the
    Jacobian over a box that interval Newton (Krawczyk) tests need.  Returns (K, Kq, Ka) as acb
    balls, or None if the box is too large for the poles to be separated or their sides decided.

    Examples
    --------
    >>> import flint, trackstab_exact as ts
    >>> P = ts.TrackParams.preset("case4").with_damping("1e-6")
    >>> K, Kq, Ka = ts.flexibility_box(P, flint.arb("0.4517", 1e-12), flint.acb("0.05", 0))
    >>> K.contains(ts.flexibility(P, "0.4517", "0.05", digits=20))
    True
    """
    check_params(params)
    model = model_for(params)
    with workprec(int(prec)):
        a = alpha if isinstance(alpha, arb) else arb(_fmpq(exact_real(alpha, "alpha", nonnegative=True)))
        if isinstance(q, acb):
            qa = q
        elif isinstance(q, arb):
            qa = acb(q)
        else:
            qa = acb_from_gauss(exact_complex(q, "q"))
        if not a > 0:
            raise ValueError("alpha must be a ball of positive numbers")
        polys = BallPolys(model.box_poly("d3", a, qa), model.box_poly("d2", a, qa),
                           [(model.box_poly("d3_" + n, a, qa), model.box_poly("d2_" + n, a, qa))
                            for n in ("dq", "dalpha")])
        deg = polys.den.degree()
        polys.extras = [(Dv if Dv.degree() <= deg else acb_poly(Dv.coeffs()[:deg + 1]), Nv)
                        for Dv, Nv in polys.extras]
        try:
            out, _ = ball_residues(polys, 0, int(prec), int(prec), None, None)
        except (PrecisionNotReached, PoleOnRealAxisError):
            return None
    return tuple(out)
