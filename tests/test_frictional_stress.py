"""The frictional stress model: docs/theory.md §2-4 (report CHC-PR-072 eq. 3-7).

Numbers are for p_c = 1, phi = 30 deg, plane strain, as in docs/theory.md §4.
"""
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st

from solids.critical_pressure import (NU_CAP_FRACTION, critical_pressure, critical_pressure_cells,
                                      critical_pressure_derivative)
from solids.frictional_stress import (CRITICAL_STATE, N_FIXED, N_MC_COMPACTION, N_MFIX, SRIVASTAVA_SUNDARESAN,
                                      compaction_ratio, frictional_stress,
                                      never_tensile_n, yield_function)
from solids.kinematics import deviator, node_shear_rate, strain_rate_norm
from solids.model import SolidsModel
from solids.stress_constants import stress_constants
from solids.stress_field import frictional_stress_field
from twophase.errors import InputError
from twophase.scene import Block, Domain, Scene, TimeControl
from solids.material import GranularMaterial

SIN30 = 0.5
N_SS = never_tensile_n(SIN30)            # sqrt(3)/(2 sin phi) = 1.732
SS, CS = SRIVASTAVA_SUNDARESAN, CRITICAL_STATE
FAST = settings(max_examples=150, deadline=None)

rate = st.floats(-1.0, 1.0, allow_nan=False)
rates = st.tuples(rate, rate, rate).filter(lambda e: math.hypot(*e) > 1e-3)


def stress(e, n, *, p_c=1.0, model=SS, n_rule=N_FIXED, cutoff=False, delta_min=0.0, sin_phi=SIN30):
    return frictional_stress(e[0], e[1], e[2], p_c, sin_phi, n, delta_min, model, n_rule, cutoff)


def principal(r):
    """Principal stresses (tension positive) of a kernel result: in-plane pair and sigma_zz."""
    sxx, syy, szz, sxy = r[3], r[4], r[5], r[6]
    mean, rad = 0.5 * (sxx + syy), math.hypot(0.5 * (sxx - syy), sxy)
    return mean + rad, mean - rad, szz


def rotate(e, alpha):
    """The plane strain rate (exx, eyy, exy) seen in axes turned by alpha."""
    c, s = math.cos(alpha), math.sin(alpha)
    R = np.array([[c, -s], [s, c]])
    E = np.array([[e[0], e[2]], [e[2], e[1]]])
    F = R @ E @ R.T
    return F[0, 0], F[1, 1], F[0, 1]


# --- critical pressure (report eq. 5) ------------------------------------------------------------
def test_critical_pressure_values_and_zero_below_nu_min():
    assert critical_pressure(0.52, 0.4, 0.64, 1.0e4) == pytest.approx(1.0e4 * 0.12 / 0.12)
    assert critical_pressure(0.5, 0.4, 0.64, 2.0) == pytest.approx(2.0 * 0.1 / 0.14)
    for nu in (0.0, 0.2, 0.4, -1.0, float("nan")):
        assert critical_pressure(nu, 0.4, 0.64, 1.0e4) == 0.0
        assert critical_pressure_derivative(nu, 0.4, 0.64, 1.0e4) == 0.0


def test_critical_pressure_slope_matches_finite_difference():
    for nu in (0.41, 0.5, 0.6, 0.639):
        h = 1e-7
        fd = (critical_pressure(nu + h, 0.4, 0.64, 3.0) - critical_pressure(nu - h, 0.4, 0.64, 3.0)) / (2 * h)
        assert critical_pressure_derivative(nu, 0.4, 0.64, 3.0) == pytest.approx(fd, rel=1e-5)


def test_critical_pressure_beyond_nu_max_is_the_finite_tangent_line():
    nu_min, nu_max, C = 0.4, 0.64, 1.0
    cap = nu_max - NU_CAP_FRACTION * (nu_max - nu_min)
    p_cap = critical_pressure(cap, nu_min, nu_max, C)
    assert p_cap == pytest.approx(1.0 / NU_CAP_FRACTION - 1.0)
    # continuous with value and slope at the cap (C^1)
    below = critical_pressure(cap - 1e-9, nu_min, nu_max, C)
    assert below == pytest.approx(p_cap, rel=1e-5)
    assert critical_pressure_derivative(cap - 1e-12, nu_min, nu_max, C) == pytest.approx(
        critical_pressure_derivative(cap, nu_min, nu_max, C), rel=1e-6)
    slope = critical_pressure_derivative(cap, nu_min, nu_max, C)
    for nu in (nu_max, nu_max + 0.01, 0.99, 5.0):
        p = critical_pressure(nu, nu_min, nu_max, C)
        assert math.isfinite(p) and p == pytest.approx(p_cap + slope * (nu - cap))
        assert critical_pressure_derivative(nu, nu_min, nu_max, C) == slope
    assert critical_pressure(0.7, nu_min, nu_max, C) > critical_pressure(0.65, nu_min, nu_max, C) > p_cap


def test_critical_pressure_cells_is_the_point_function():
    m = GranularMaterial(nu_min=0.4, nu_max=0.64, C=123.0)
    nu = np.linspace(0.0, 0.8, 41).reshape(41, 1)[:, [0, 0]].T      # non-contiguous input is fine
    p_c, slope = critical_pressure_cells(nu, m)
    assert p_c.shape == nu.shape
    for (i, j), x in np.ndenumerate(nu):
        assert p_c[i, j] == critical_pressure(x, 0.4, 0.64, 123.0)
        assert slope[i, j] == critical_pressure_derivative(x, 0.4, 0.64, 123.0)
    assert np.all(np.isfinite(p_c)) and np.all(np.diff(p_c[0]) >= 0)


# --- kinematics (docs/theory.md §2) ----------------------------------------------------------------
def test_deviator_is_traceless_3d_and_norm_is_regularised():
    s11, s22, s33, s12 = deviator(-1.0, 0.0, 0.0)
    assert (s11, s22, s33, s12) == pytest.approx((-2 / 3, 1 / 3, 1 / 3, 0.0))
    assert strain_rate_norm(-1.0, 0.0, 0.0, 0.0) == pytest.approx(math.sqrt(2 / 3))
    assert strain_rate_norm(0.0, 0.0, 0.5, 0.0) == pytest.approx(math.sqrt(0.5))
    assert strain_rate_norm(0.0, 0.0, 0.0, 1e-3) == pytest.approx(1e-3)


def test_node_shear_rate_is_exact_for_a_linear_field_including_the_edges():
    nx, ny, dx = 5, 4, 0.1
    xf, yf = np.arange(nx + 1) * dx, np.arange(ny + 1) * dx
    xc, yc = xf[:-1] + dx / 2, yf[:-1] + dx / 2
    u = 0.3 * xf[:, None] + 0.7 * yc[None, :]          # du/dy = 0.7
    v = -0.2 * xc[:, None] - 0.1 * yf[None, :]         # dv/dx = -0.2
    g = node_shear_rate(u, v, dx)
    assert g.shape == (nx + 1, ny + 1)
    assert np.allclose(g, 0.25)


def test_node_shear_rate_edges_copy_the_nearest_interior_derivative():
    rng = np.random.default_rng(1)
    nx, ny, dx = 4, 3, 0.5
    u, v = rng.normal(size=(nx + 1, ny)), rng.normal(size=(nx, ny + 1))
    g = node_shear_rate(u, v, dx)
    dudy = np.diff(u, axis=1) / dx                      # interior rows j = 1..ny-1
    dvdx = np.diff(v, axis=0) / dx                      # interior columns i = 1..nx-1
    dudy = np.concatenate([dudy[:, :1], dudy, dudy[:, -1:]], axis=1)
    dvdx = np.concatenate([dvdx[:1], dvdx, dvdx[-1:]], axis=0)
    assert np.allclose(g, 0.5 * (dudy + dvdx))


# --- section 4 item 1: critical state ---------------------------------------------------------------
@pytest.mark.parametrize("n", [1.03, N_SS, 2.0, 5.0])
@pytest.mark.parametrize("e", [(1.0, -1.0, 0.0), (0.0, 0.0, 0.7), (-0.3, 0.3, 0.4)])
def test_critical_state_is_linear_mohr_coulomb(n, e):
    r = stress(e, n)
    assert r[0] == pytest.approx(1.0) and r[1] == pytest.approx(SIN30)
    s1, s2, s3 = principal(r)
    assert (-s2, -s1, -s3) == pytest.approx((1.5, 0.5, 1.0))


def test_critical_state_model_ignores_dilation():
    for e in [(-1.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.2, -0.9, 0.3)]:
        r = stress(e, 5.0, p_c=2.0, model=CS)
        assert r[0] == 2.0 and r[1] == pytest.approx(2.0 * SIN30)
    assert sorted(-x for x in principal(stress((1.0, -1.0, 0.0), 5.0, model=CS))) == pytest.approx([0.5, 1.0, 1.5])


# --- section 4 item 4: uniaxial compaction ---------------------------------------------------------
@pytest.mark.parametrize("n, expected", [(1.03, (1.595, 0.748, 0.748)), (N_SS, (1.918, 1.533, 1.533)),
                                         (5.0, (2.441, 2.441, 2.441))])
def test_uniaxial_compaction(n, expected):
    r = stress((-1.0, 0.0, 0.0), n)
    assert (-r[3], -r[4], -r[5]) == pytest.approx(expected, abs=6e-4)
    assert r[6] == 0.0


def test_cap_tip_is_isotropic_with_zero_yield_function():
    r = stress((-1.0, 0.0, 0.0), 5.0)
    assert r[1] == 0.0 and r[0] == pytest.approx(1.25 ** 4)
    assert compaction_ratio(-1.0, math.sqrt(2 / 3), SIN30, 5.0) == 1.25


# --- section 4 item 5: uniaxial extension ----------------------------------------------------------
@pytest.mark.parametrize("n", [1.03, 1.5, N_SS])
def test_uniaxial_extension_has_no_pressure(n):
    r = stress((1.0, 0.0, 0.0), n)
    assert 0.0 <= r[0] <= 1e-9 and 0.0 <= r[1] <= 1e-9


def test_uniaxial_extension_keeps_pressure_for_large_n():
    assert stress((1.0, 0.0, 0.0), 5.0)[0] == pytest.approx((1 - N_SS / 5.0) ** 4)


# --- section 4 items 2 and 3: tension ------------------------------------------------------------------
@FAST
@given(rates, st.sampled_from([1.03, N_SS]))
def test_never_tensile_without_cutoff_for_n_ss_and_1_03(e, n):
    assert max(principal(stress(e, n))) <= 1e-12


@FAST
@given(rates)
def test_mfix_rule_is_never_tensile(e):
    assert max(principal(stress(e, 5.0, n_rule=N_MFIX))) <= 1e-12


@FAST
@given(rates, st.sampled_from([2.0, 5.0]))
def test_tension_bounded_without_cutoff_and_absent_with_it(e, n):
    assert max(principal(stress(e, n))) <= 0.07
    assert max(principal(stress(e, n, cutoff=True))) <= 1e-12


def test_tension_occurs_for_n_2_and_5_and_reaches_0_07_for_n_5():
    theta = np.linspace(0.0, 2 * np.pi, 20001)
    worst = {n: max(max(principal(stress((math.cos(t), math.sin(t), 0.0), n))) for t in theta) for n in (2.0, 5.0)}
    assert 0.005 < worst[2.0] < 0.02
    assert 0.065 < worst[5.0] < 0.072
    worst_cut = max(max(principal(stress((math.cos(t), math.sin(t), 0.0), 5.0, cutoff=True))) for t in theta)
    assert worst_cut <= 1e-12


def test_cutoff_makes_the_largest_principal_stress_exactly_zero_and_leaves_compressive_states_alone():
    r = stress((1.0, 0.0, 0.0), 5.0, cutoff=True)
    assert max(principal(r)) == pytest.approx(0.0, abs=1e-14)
    for e in [(-1.0, 0.0, 0.0), (1.0, -1.0, 0.3)]:
        assert stress(e, 5.0, cutoff=True) == pytest.approx(stress(e, 5.0))


def test_cutoff_applies_to_the_critical_state_model_at_high_friction():
    sin_phi = math.sin(math.radians(70.0))            # sqrt(2) sin(phi) s_max > 1 for extension
    e = (1.0, 0.0, 0.0)
    assert max(principal(stress(e, 5.0, model=CS, sin_phi=sin_phi))) > 0.0
    assert max(principal(stress(e, 5.0, model=CS, sin_phi=sin_phi, cutoff=True))) <= 1e-12


# --- the n rule -----------------------------------------------------------------------------------
def test_mfix_rule_switches_n_by_the_sign_of_the_divergence():
    compacting, dilating = (-0.8, 0.1, 0.2), (0.8, -0.1, 0.2)
    assert stress(compacting, 5.0, n_rule=N_MFIX) == pytest.approx(stress(compacting, 1.03))
    assert stress(dilating, 5.0, n_rule=N_MFIX) == pytest.approx(stress(dilating, N_SS))
    assert stress((1.0, -1.0, 0.0), 5.0, n_rule=N_MFIX) == pytest.approx(stress((1.0, -1.0, 0.0), 5.0))


def test_mc_compaction_rule_takes_1_03_only_where_the_material_compacts():
    compacting, dilating = (-0.8, 0.1, 0.2), (0.8, -0.1, 0.2)
    assert stress(compacting, 5.0, n_rule=N_MC_COMPACTION) == pytest.approx(stress(compacting, 1.03))
    assert stress(dilating, 5.0, n_rule=N_MC_COMPACTION) == pytest.approx(stress(dilating, 5.0))
    assert stress(compacting, 5.0, n_rule=N_MC_COMPACTION) != pytest.approx(stress(compacting, 5.0))


# --- structure of the stress -----------------------------------------------------------------------
@FAST
@given(rates, st.sampled_from([1.03, N_SS, 5.0]), st.floats(0.0, math.pi), st.booleans())
def test_stress_is_objective_and_coaxial(e, n, alpha, cutoff):
    r = stress(e, n, cutoff=cutoff)
    sig = np.array([[r[3], r[6]], [r[6], r[4]]])
    E = np.array([[e[0], e[2]], [e[2], e[1]]])
    assert np.allclose(sig @ E, E @ sig, atol=1e-12)               # shares the strain rate's axes
    # p = p_c b^(n-1) has an infinite slope at b = 0 for n < 2, and for n = sqrt3/(2 sin phi) b = 0 is
    # exactly uniaxial extension: a round-off of 1e-16 in b there moves p by ~1e-12 (hence atol 1e-9).
    b = compaction_ratio(e[0] + e[1], strain_rate_norm(*e, 0.0), SIN30, n)
    assume(n > 1.5 or not 0.0 < b < 1e-6)     # for n = 1.03, b = 1e-16 already gives p = 0.33 p_c
    q = stress(rotate(e, alpha), n, cutoff=cutoff)
    c, s = math.cos(alpha), math.sin(alpha)
    R = np.array([[c, -s], [s, c]])
    assert np.allclose([[q[3], q[6]], [q[6], q[4]]], R @ sig @ R.T, atol=1e-9)
    assert q[5] == pytest.approx(r[5], abs=1e-9) and q[0] == pytest.approx(r[0], abs=1e-9)


@FAST
@given(rates, st.sampled_from([1.03, N_SS, 5.0]), st.floats(1e-3, 1e3))
def test_stress_is_rate_independent_when_delta_min_is_negligible(e, n, scale):
    a = stress(e, n, delta_min=0.0)
    b = stress(tuple(scale * x for x in e), n, delta_min=0.0)
    assert b[:2] == pytest.approx(a[:2], rel=1e-9, abs=1e-9)       # abs: see the objectivity test
    assert b[3:] == pytest.approx(a[3:], rel=1e-9, abs=1e-9)


def test_stress_tends_to_isotropic_p_c_as_the_material_comes_to_rest():
    for scale in (1e-6, 1e-9):
        r = stress((-scale, 0.0, scale), 5.0, delta_min=1e-3)
        assert r[0] == pytest.approx(1.0, rel=1e-2) and max(abs(r[3] + 1), abs(r[4] + 1), abs(r[6])) < 1e-2


@FAST
@given(rates, st.sampled_from([1.03, N_SS, 2.0, 5.0]))
def test_yield_function_eq7_and_viscosity_agree_with_the_kernel(e, n):
    r = stress(e, n, delta_min=1e-3)
    assert r[1] == pytest.approx(yield_function(r[0], 1.0, SIN30, n), rel=1e-9, abs=1e-12)
    delta = strain_rate_norm(e[0], e[1], e[2], 1e-3)
    assert r[2] == pytest.approx(r[1] / (math.sqrt(2) * delta))
    s11, s22, s33, s12 = deviator(*e)
    assert r[3] == pytest.approx(-r[0] + 2 * r[2] * s11, abs=1e-12)
    assert r[5] == pytest.approx(-r[0] + 2 * r[2] * s33, abs=1e-12)
    assert r[6] == pytest.approx(2 * r[2] * s12, abs=1e-12)


@settings(max_examples=300, deadline=None)
@given(rates, st.floats(0.0, 0.999), st.sampled_from([1.03, N_SS, 2.0, 5.0]), st.booleans(), st.booleans(),
       st.sampled_from([SS, CS]))
def test_pressure_and_yield_function_are_never_negative(e, nu, n, cutoff, mfix, model):
    p_c = critical_pressure(nu, 0.4, 0.64, 1.0e4)
    r = stress(e, n, p_c=p_c, model=model, n_rule=N_MFIX if mfix else N_FIXED, cutoff=cutoff, delta_min=1e-6)
    assert all(math.isfinite(x) for x in r)
    assert r[0] >= 0.0 and r[1] >= 0.0 and r[2] >= 0.0


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.4, 0.64 - 1e-9, 0.64 - 1e-4, 0.64, 0.7])
def test_pressure_and_yield_function_non_negative_at_the_packing_limits(nu):
    p_c = critical_pressure(nu, 0.4, 0.64, 1.0e4)
    for e in [(-1.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, 0.0)]:
        r = stress(e, 5.0, p_c=p_c, delta_min=1e-6, cutoff=True)
        assert all(math.isfinite(x) for x in r) and r[0] >= 0.0 and r[1] >= 0.0


# --- the grid kernel ---------------------------------------------------------------------------------
def _cell_rates(u, v, dx):
    """Independent numpy version of the grid discretisation (stress_field module text)."""
    exx = np.diff(u, axis=0) / dx
    eyy = np.diff(v, axis=1) / dx
    g = node_shear_rate(u, v, dx)
    exy = 0.25 * (g[:-1, :-1] + g[1:, :-1] + g[:-1, 1:] + g[1:, 1:])
    return exx, eyy, exy


@pytest.mark.parametrize("kw", [dict(), dict(n_rule="mfix", tension_cutoff=False),
                                dict(stress_model="critical-state"), dict(n=1.03, tension_cutoff=False)])
def test_grid_kernel_matches_the_point_functions(kw):
    rng = np.random.default_rng(7)
    nx, ny, dx = 6, 5, 0.02
    u, v = rng.normal(size=(nx + 1, ny)) * 0.01, rng.normal(size=(nx, ny + 1)) * 0.01
    nu = rng.uniform(0.3, 0.66, size=(nx, ny))
    m = GranularMaterial(**kw)
    out = frictional_stress_field(u, v, nu, dx, m)
    exx, eyy, exy = _cell_rates(u, v, dx)
    sin_phi, n, dmin, model, n_rule, cutoff = stress_constants(m).point_law()
    for i in range(nx):
        for j in range(ny):
            p_c = critical_pressure(nu[i, j], m.nu_min, m.nu_max, m.C)
            r = frictional_stress(exx[i, j], eyy[i, j], exy[i, j], p_c, sin_phi, n, dmin, model, n_rule, cutoff)
            assert [a[i, j] for a in out] == pytest.approx(list(r), rel=1e-12, abs=1e-9)


def test_grid_kernel_uses_a_given_node_shear_and_fills_given_arrays():
    nx, ny, dx = 3, 2, 0.1
    u, v, nu = np.zeros((nx + 1, ny)), np.zeros((nx, ny + 1)), np.full((nx, ny), 0.55)
    gamma = np.full((nx + 1, ny + 1), 0.5)
    m = GranularMaterial()
    first = frictional_stress_field(u, v, nu, dx, m, node_shear=gamma)
    again = frictional_stress_field(u, v, nu, dx, m, node_shear=gamma, out=first)
    assert again is first
    r = frictional_stress(0.0, 0.0, 0.5, critical_pressure(0.55, 0.4, 0.64, m.C), *stress_constants(m).point_law())
    assert np.allclose(first.sxy, r[6]) and np.allclose(first.p, r[0])


def test_zero_velocity_field_gives_finite_isotropic_stress():
    m = GranularMaterial(delta_min=1e-6, C=1e4)
    nx, ny = 4, 3
    nu = np.array([[0.3, 0.45, 0.55], [0.6, 0.639, 0.64], [0.7, 0.4, 0.5], [0.0, 0.62, 0.5]])
    out = frictional_stress_field(np.zeros((nx + 1, ny)), np.zeros((nx, ny + 1)), nu, 0.02, m)
    p_c, _ = critical_pressure_cells(nu, m)
    for a in out:
        assert np.all(np.isfinite(a))
    assert np.array_equal(out.p, p_c)
    assert np.allclose(out.A, p_c * 0.5)
    assert np.allclose(out.mu, p_c * 0.5 / (math.sqrt(2) * 1e-6))
    for a in (out.sxx, out.syy, out.szz):
        assert np.allclose(a, -p_c)
    assert np.all(out.sxy == 0.0)


def test_grid_kernel_rejects_mismatched_shapes():
    with pytest.raises(ValueError):
        frictional_stress_field(np.zeros((4, 3)), np.zeros((3, 3)), np.zeros((3, 3)), 0.1, GranularMaterial())


# --- bad parameters ------------------------------------------------------------------------------------
@pytest.mark.parametrize("kw, name", [(dict(phi_deg=95.0), "solids.phi_deg"), (dict(phi_deg=0.0), "solids.phi_deg"),
                                      (dict(n=1.0), "solids.n"), (dict(nu_max=0.3), "solids.nu_max"),
                                      (dict(C=-1.0), "solids.C"), (dict(delta_min=0.0), "solids.delta_min"),
                                      (dict(stress_model="mohr"), "solids.stress_model"),
                                      (dict(n_rule="auto"), "solids.n_rule")])
def test_bad_material_parameters_raise_input_error_naming_them(kw, name):
    with pytest.raises(InputError, match=name.replace(".", r"\.")):
        GranularMaterial(**kw)


def test_mfix_rule_needs_phi_below_60_degrees():
    """n = sqrt(3)/(2 sin phi) <= 1 at phi >= 60 deg: no yield surface. Refused by the point law and
    by the implicit solver alike (the solver's constants once let phi = 65 deg run with n = 0.956)."""
    with pytest.raises(InputError, match=r"solids\.phi_deg"):
        stress_constants(GranularMaterial(phi_deg=65.0, n_rule="mfix"))
    scene = Scene(solids=GranularMaterial(phi_deg=65.0, n_rule="mfix"), domain=Domain(0.2, 0.2, 0.05),
                  blocks=(Block(0.0, 0.2, 0.0, 0.1, 0.5),), time=TimeControl(end_time=0.1))
    with pytest.raises(InputError, match=r"solids\.phi_deg.*60"):
        SolidsModel(scene)
    with pytest.raises(InputError, match=r"solids\.phi_deg"):
        frictional_stress_field(np.zeros((2, 1)), np.zeros((1, 2)), np.full((1, 1), 0.5), 0.1,
                                GranularMaterial(phi_deg=65.0, n_rule="mfix"))
    assert stress_constants(GranularMaterial(phi_deg=65.0, n_rule="fixed", n=5.0)).n == 5.0
