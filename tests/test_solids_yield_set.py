"""The projection onto the convex yield set K (solids/yield_set.py) against the point law
(solids/frictional_stress.py) and the properties of a Euclidean projection onto a convex set.

Stresses are plane-strain tuples (xx, yy, zz, xy), tension positive; the Frobenius product counts
xy twice (sigma : eps = sxx exx + syy eyy + szz ezz + 2 sxy exy).
"""
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st

from solids.frictional_stress import (CRITICAL_STATE, N_FIXED, N_MC_COMPACTION, N_MFIX, SRIVASTAVA_SUNDARESAN,
                                      frictional_stress)
from solids.stress_constants import stress_constants
from solids.yield_set import MODEL_CRITICAL, MODEL_SS, project_principal, project_stress
from solids.material import GranularMaterial

SIN_PHI = 0.5                                # phi = 30 deg
N_NEVER_TENSILE = math.sqrt(3.0) / (2.0 * SIN_PHI)
FAST = settings(max_examples=100, deadline=None)

angle = st.floats(0.0, 2.0 * math.pi, allow_nan=False)
unit = st.floats(-1.0, 1.0, allow_nan=False)
p_cs = st.floats(1e-2, 1e5, allow_nan=False)
# (n_dil, n_com) of the fixed-n envelopes and of MFIX's switched n
ENVELOPES = [(1.03, 1.03), (N_NEVER_TENSILE, N_NEVER_TENSILE), (2.0, 2.0), (5.0, 5.0)]
MFIX = (N_NEVER_TENSILE, 1.03)
MC_COMPACTION = (5.0, 1.03)                  # n_rule "mc-compaction" with n = 5


def frob(a):
    a = np.asarray(a, dtype=float)
    return math.sqrt(a[0] ** 2 + a[1] ** 2 + a[2] ** 2 + 2.0 * a[3] ** 2)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + 2.0 * a[3] * b[3]


def direction(theta, psi):
    """A Frobenius-unit plane-strain rate (exx, eyy, exy) from two angles covering the unit sphere
    {exx^2 + eyy^2 + 2 exy^2 = 1}."""
    return (math.cos(theta) * math.cos(psi), math.sin(theta) * math.cos(psi), math.sin(psi) / math.sqrt(2.0))


def proj(x, p_c, n_dil, n_com, model=MODEL_SS, cutoff=False, sin_phi=SIN_PHI):
    return np.array(project_stress(x[0], x[1], x[2], x[3], p_c, sin_phi, n_dil, n_com, model, cutoff))


def principal(s):
    c, r = 0.5 * (s[0] + s[1]), math.hypot(0.5 * (s[0] - s[1]), s[3])
    return c + r, c - r, s[2]


def envelope_q(p, p_c, n_dil, n_com, sin_phi=SIN_PHI):
    """q(p) = sqrt2 sin(phi) p [n - (n-1) (p/p_c)^(1/(n-1))], the n of the branch (p < p_c dilation)."""
    n = n_dil if p < p_c else n_com
    return math.sqrt(2.0) * sin_phi * p * (n - (n - 1.0) * (p / p_c) ** (1.0 / (n - 1.0)))


def p_tip(p_c, n_com):
    return p_c * (n_com / (n_com - 1.0)) ** (n_com - 1.0)


def in_K(s, p_c, n_dil, n_com, *, cutoff, model=MODEL_SS, tol=1e-9):
    """Independent membership test of K (q <= q(p), 0 <= p <= p_tip; the disc for critical state)
    and, with the cut-off, of the compressive cone."""
    scale = tol * (p_c + frob(s))
    p = -(s[0] + s[1] + s[2]) / 3.0
    q = frob((s[0] + p, s[1] + p, s[2] + p, s[3]))
    if model == MODEL_CRITICAL:
        ok = abs(p - p_c) <= scale and q <= math.sqrt(2.0) * SIN_PHI * p_c + scale
    else:
        if p < -scale or p > p_tip(p_c, n_com) + scale:
            return False
        pp = min(max(p, 0.0), p_tip(p_c, n_com))
        ok = q <= envelope_q(pp, p_c, n_dil, n_com) + scale
    if cutoff:
        ok = ok and max(principal(s)) <= scale
    return ok


def random_stress(rng, scale):
    return rng.normal(0.0, scale, 4)


# --- 1. the projection agrees with the point law ---------------------------------------------
@pytest.mark.parametrize("n", [1.03, N_NEVER_TENSILE, 2.0, 5.0], ids=["n1.03", "n_sqrt3_2sin", "n2", "n5"])
@FAST
@given(theta=angle, psi=st.floats(-math.pi / 2, math.pi / 2), t=st.floats(0.0, 10.0), p_c=p_cs)
def test_point_law_stress_plus_normal_projects_back(n, theta, psi, t, p_c):
    """sigma(eps) of the point law lies on the boundary of K with outward normal eps, so
    sigma + t eps_hat (t >= 0) projects back onto sigma: the associated flow rule."""
    e = direction(theta, psi)
    r = frictional_stress(e[0], e[1], e[2], p_c, SIN_PHI, n, 1e-14, SRIVASTAVA_SUNDARESAN, N_FIXED, False)
    sigma = np.array(r[3:7])
    x = sigma + t * p_c * np.array([e[0], e[1], 0.0, e[2]])
    y = proj(x, p_c, n, n)
    assert frob(y - sigma) <= 1e-8 * p_c * (1.0 + t), (sigma, y)


@pytest.mark.parametrize("rule, envelope", [(N_MFIX, MFIX), (N_MC_COMPACTION, MC_COMPACTION)],
                         ids=["mfix", "mc-compaction"])
@FAST
@given(theta=angle, psi=st.floats(-math.pi / 2, math.pi / 2), t=st.floats(0.0, 10.0), p_c=p_cs)
def test_point_law_switched_n_projects_back(rule, envelope, theta, psi, t, p_c):
    """The point law with a switched n (n = 5 given) is a fixed point of the projection onto the
    set with the same (n_dil, n_com)."""
    e = direction(theta, psi)
    r = frictional_stress(e[0], e[1], e[2], p_c, SIN_PHI, 5.0, 1e-14, SRIVASTAVA_SUNDARESAN, rule, False)
    sigma = np.array(r[3:7])
    x = sigma + t * p_c * np.array([e[0], e[1], 0.0, e[2]])
    y = proj(x, p_c, *envelope)
    assert frob(y - sigma) <= 1e-8 * p_c * (1.0 + t), (sigma, y)


@FAST
@given(theta=angle, psi=st.floats(-math.pi / 2, math.pi / 2), t=st.floats(0.0, 10.0), p_c=p_cs)
def test_point_law_critical_state_projects_back(theta, psi, t, p_c):
    e = direction(theta, psi)
    assume(math.hypot(e[0] - e[1], 2.0 * e[2]) > 1e-6)   # a pure dilation has no deviator direction
    r = frictional_stress(e[0], e[1], e[2], p_c, SIN_PHI, 5.0, 1e-14, CRITICAL_STATE, N_FIXED, False)
    sigma = np.array(r[3:7])
    x = sigma + t * p_c * np.array([e[0], e[1], 0.0, e[2]])
    y = proj(x, p_c, 2.0, 2.0, model=MODEL_CRITICAL)
    assert frob(y - sigma) <= 1e-8 * p_c * (1.0 + t), (sigma, y)


def test_yield_set_constants_of_materials():
    m = GranularMaterial(phi_deg=30.0, n=5.0)
    assert stress_constants(m).yield_set() == pytest.approx((0.5, 5.0, 5.0, MODEL_SS, True))
    m = GranularMaterial(phi_deg=30.0, n_rule="mfix", tension_cutoff=False)
    s, nd, nc, mod, cut = stress_constants(m).yield_set()
    assert (nd, nc, mod, cut) == (pytest.approx(N_NEVER_TENSILE), 1.03, MODEL_SS, False)
    assert stress_constants(GranularMaterial(stress_model="critical-state")).yield_set()[3] == MODEL_CRITICAL


def test_mc_compaction_rule_moves_the_cap_tip_and_keeps_the_dilation_branch():
    """n_rule "mc-compaction": the report's n = 5 where p < p_c, 1.03 where p > p_c. An isotropic
    compression far beyond the cap projects onto its tip, p = p_c (n/(n-1))^(n-1) (docs/theory.md
    §3): 1.112 p_c with n_com = 1.03, against 2.441 p_c for n = 5 throughout. A point that
    projects onto the dilation side (p < p_c) lands where it does for n = 5 throughout."""
    m = GranularMaterial(phi_deg=30.0, n=5.0, n_rule="mc-compaction")
    assert stress_constants(m).yield_set() == pytest.approx((0.5, 5.0, 1.03, MODEL_SS, True))
    p_c = 100.0
    squeeze = np.array([-10.0, -10.0, -10.0, 0.0]) * p_c
    assert -proj(squeeze, p_c, *MC_COMPACTION)[:3].mean() == pytest.approx(p_c * (1.03 / 0.03) ** 0.03, rel=1e-9)
    assert -proj(squeeze, p_c, 5.0, 5.0)[:3].mean() == pytest.approx(p_c * 1.25 ** 4, rel=1e-9)
    shear = np.array([-0.2, -0.6, -0.4, 0.5]) * p_c
    y = proj(shear, p_c, *MC_COMPACTION)
    assert frob(y - shear) > 0.1 * p_c and -y[:3].mean() < p_c          # outside K, onto the dilation side
    assert y == pytest.approx(proj(shear, p_c, 5.0, 5.0), abs=1e-9 * p_c)


# --- 2. properties of a projection ---------------------------------------------------------
CASES = [(nd, nc, MODEL_SS, cut) for nd, nc in ENVELOPES + [MFIX, MC_COMPACTION] for cut in (False, True)] + [(2.0, 2.0, MODEL_CRITICAL, False)]
CASE_IDS = [f"n{nd:.3g}-{nc:.3g}-{'crit' if mod else 'ss'}-{'cut' if cut else 'nocut'}" for nd, nc, mod, cut in CASES]


@pytest.mark.parametrize("case", CASES, ids=CASE_IDS)
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), p_c=p_cs, spread=st.floats(0.05, 5.0))
def test_projection_is_idempotent_nonexpansive_and_lands_in_K(case, seed, p_c, spread):
    n_dil, n_com, model, cutoff = case
    rng = np.random.default_rng(seed)
    x = random_stress(rng, spread * p_c) - rng.uniform(0, 2) * p_c * np.array([1, 1, 1, 0])
    y = x + random_stress(rng, spread * p_c) * rng.uniform(0, 1)
    px = proj(x, p_c, n_dil, n_com, model, cutoff)
    py = proj(y, p_c, n_dil, n_com, model, cutoff)
    tol = 1e-9 * p_c * (1.0 + spread)
    assert np.all(np.isfinite(px))
    assert in_K(px, p_c, n_dil, n_com, cutoff=cutoff, model=model), px
    assert frob(proj(px, p_c, n_dil, n_com, model, cutoff) - px) <= tol
    assert frob(px - py) <= frob(x - y) + tol
    # the residual is an outward normal: <x - P(x), P(y) - P(x)> <= 0 for the feasible P(y)
    assert dot(x - px, py - px) <= tol * (frob(x - px) + frob(py - px) + p_c)


def random_feasible(rng, p_c, n_dil, n_com, cutoff, model):
    """A point of K (of K cut by the compressive cone) drawn independently of project_stress:
    p in [0, p_tip], q = a * q(p), a random deviator direction; rejected if tensile under the cut-off."""
    for _ in range(1000):
        if model == MODEL_CRITICAL:
            p, qmax = p_c, math.sqrt(2.0) * SIN_PHI * p_c
        else:
            p = rng.uniform(0.0, p_tip(p_c, n_com))
            qmax = envelope_q(p, p_c, n_dil, n_com)
        a = rng.choice([1.0, rng.uniform(0, 1)])
        # a unit deviator (d1, d2, d3) in principal axes, rotated in-plane by alpha
        d = rng.normal(size=3)
        d -= d.mean()
        nd = np.linalg.norm(d)
        if nd == 0:
            continue
        d *= a * qmax / nd
        s1, s2, s3 = d - p
        if cutoff and max(s1, s2, s3) > 0:
            continue
        al = rng.uniform(0, math.pi)
        c, h = 0.5 * (s1 + s2), 0.5 * (s1 - s2)
        return np.array([c + h * math.cos(2 * al), c - h * math.cos(2 * al), s3, h * math.sin(2 * al)])
    raise AssertionError("no feasible point drawn")


@pytest.mark.parametrize("case", [(5.0, 5.0), (2.0, 2.0), MFIX], ids=["n5", "n2", "mfix"])
@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), p_c=p_cs, spread=st.floats(0.05, 3.0))
def test_cutoff_projection_is_the_closest_feasible_point(case, seed, p_c, spread):
    """With the tension cut-off, no independently drawn point of K ∩ {sigma_i <= 0} is closer to x
    than P(x) (the random points include the envelope itself, a = 1)."""
    n_dil, n_com = case
    rng = np.random.default_rng(seed)
    x = random_stress(rng, spread * p_c) - rng.uniform(-0.5, 2) * p_c * np.array([1, 1, 1, 0])
    px = proj(x, p_c, n_dil, n_com, MODEL_SS, True)
    d0 = frob(x - px)
    tol = 1e-9 * p_c * (1.0 + spread)
    for _ in range(100):
        y = random_feasible(rng, p_c, n_dil, n_com, True, MODEL_SS)
        assert frob(x - y) >= d0 - tol, (x, px, y)
        # the segment from P(x) towards y is feasible (convexity): none of it may be closer either
        for s in (1e-3, 1e-2, 0.1):
            z = px + s * (y - px)
            assert frob(x - z) >= d0 - tol, (x, px, z)


def test_tensile_points_without_cutoff_and_none_with_it():
    """n = 5 without the cut-off has tensile boundary points (eq. 4 item 3); the cut-off removes them
    and the never-tensile n has none."""
    rng = np.random.default_rng(1)
    worst = {}
    for name, n, cut in (("n5", 5.0, False), ("n5cut", 5.0, True), ("nnt", N_NEVER_TENSILE, False)):
        top = -math.inf
        for _ in range(3000):
            x = random_stress(rng, 2.0) - rng.uniform(0, 1) * np.array([1, 1, 1, 0])
            top = max(top, max(principal(proj(x, 1.0, n, n, MODEL_SS, cut))))
        worst[name] = top
    assert worst["n5"] > 0.02
    assert worst["n5cut"] <= 1e-12
    assert worst["nnt"] <= 1e-12


def test_zero_critical_pressure_gives_zero_stress():
    rng = np.random.default_rng(2)
    for _ in range(50):
        x = random_stress(rng, 1e3)
        for nd, nc, mod, cut in CASES:
            assert np.all(proj(x, 0.0, nd, nc, mod, cut) == 0.0)


def test_pure_pressure_vertices():
    """Trial stresses on the hydrostatic axis: tension projects to the apex 0, strong compression to
    the cap tip p_tip = p_c (n/(n-1))^(n-1), anything in between is inside and stays."""
    for n in (1.03, N_NEVER_TENSILE, 5.0):
        pt = p_tip(1.0, n)
        assert proj((1.0, 1.0, 1.0, 0.0), 1.0, n, n) == pytest.approx([0, 0, 0, 0], abs=1e-12)
        assert proj((-3 * pt,) * 3 + (0.0,), 1.0, n, n) == pytest.approx([-pt, -pt, -pt, 0], rel=1e-12)
        assert proj((-0.5 * pt,) * 3 + (0.0,), 1.0, n, n) == pytest.approx([-0.5 * pt] * 3 + [0], rel=1e-12)


def test_project_principal_keeps_order_and_axes():
    """project_stress keeps the eigenvectors: the projected in-plane principal direction is the trial's."""
    rng = np.random.default_rng(3)
    for _ in range(200):
        x = random_stress(rng, 1.0) - 0.5 * np.array([1, 1, 1, 0])
        y = proj(x, 1.0, 5.0, 5.0, MODEL_SS, True)
        a1, a2, a3 = principal(x)
        b = project_principal(a1, a2, a3, 1.0, SIN_PHI, 5.0, 5.0, MODEL_SS, True)
        assert sorted(principal(y)) == pytest.approx(sorted(b), abs=1e-10)
        if abs(y[0] - y[1]) + abs(y[3]) > 1e-8 and abs(x[0] - x[1]) + abs(x[3]) > 1e-8:
            ang_x = math.atan2(2 * x[3], x[0] - x[1])
            ang_y = math.atan2(2 * y[3], y[0] - y[1])
            d = (ang_x - ang_y) % (2 * math.pi)
            assert min(d, 2 * math.pi - d) < 1e-6 or abs(d - math.pi) < 1e-6


# --- n = 1.03 on the dilation branch: b = (p/p_c)^(1/(n-1)) = (p/p_c)^33.3 --------------------
X_N103 = np.array([-0.41235884, 0.20311913, -0.57910328, -0.43720583])   # p0 = 0.26 p_c, q0 = 0.82 p_c
Y_N103 = np.array([-0.35284322, 0.30881435, -0.51828968, -0.35767125])


def test_projection_n103_dilation_branch_is_the_closest_point():
    """P(y) is in K, so by the variational inequality <x - P(x), P(y) - P(x)> <= 0 and no point of the
    segment from P(x) to P(y) may be closer to x than P(x)."""
    px = proj(X_N103, 1.0, 1.03, 1.03)
    py = proj(Y_N103, 1.0, 1.03, 1.03)
    assert in_K(py, 1.0, 1.03, 1.03, cutoff=False)
    z = px + 0.09 * (py - px)
    assert frob(X_N103 - z) >= frob(X_N103 - px) - 1e-12
    assert dot(X_N103 - px, py - px) <= 1e-9

