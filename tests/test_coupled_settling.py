"""The coupled solids-liquid step (coupling/model.py) against what a suspension must do at the start
of batch settling, before a bed forms: grains settle at Stokes' speed when dilute, at Richardson &
Zaki's u_t (1 - nu)^n when hindered (the drag law's own batch-settling speed, coupling/drag.py), with
the same speed at a step 1e5 times the grains' relaxation time as at a short one; the mixture's
volume flux stays divergence-free and the solids mass is exact."""
import numpy as np
import pytest

from coupling.drag import relaxation_time, stokes_speed
from coupling.model import CoupledModel
from fluid.material import FluidMaterial
from solids.material import GranularMaterial
from twophase.errors import InputError
from twophase.scene import Block, Boundaries, Domain, Scene, TimeControl, Wall

RHO_S, RHO_F, MU, G, N = 2650.0, 1000.0, 1e-3, 9.81, 4.7
H, W, DX = 0.02, 0.004, 0.001


def column(nu0, d, dt=0.0):
    mat = GranularMaterial(density=RHO_S, phi_deg=30, nu_min=0.5, nu_max=0.64, C=0.005 * RHO_S * G)
    wall = Wall("free-slip")
    scene = Scene(name="column", phases=("solids", "fluid"), domain=Domain(W, H, DX), gravity=(0.0, -G),
                  solids=mat, fluid=FluidMaterial(RHO_F, MU), boundaries=Boundaries(wall, wall, wall, wall),
                  blocks=(Block(0.0, W, 0.0, 0.015, nu0),), particles_per_cell=2,
                  time=TimeControl(end_time=100.0, dt=dt, cfl=0.5))
    return CoupledModel(scene, diameter=d, rz_exponent=N)


def interior_speed(model, steps, dt=None):
    for _ in range(steps):
        model.advance(dt if dt else model.stable_dt())
    P = model.solids.particles
    inside = (P.y > 0.004) & (P.y < 0.01)
    return float(np.median(-P.v[inside])), model


def test_a_dilute_suspension_settles_at_stokes_speed():
    speed, m = interior_speed(column(0.001, 100e-6), 4)
    u_st = stokes_speed(100e-6, RHO_S, RHO_F, MU, G)
    assert abs(speed / u_st - 1.0) < 0.02  # the bound
    assert speed / u_st == pytest.approx((1 - 0.001) ** N, rel=1e-4)  # the hindrance of nu0 = 0.001 itself
    assert m.solver_status().converged


@pytest.mark.parametrize("nu0", [0.1, 0.3])
def test_a_hindered_suspension_settles_at_richardson_zakis_speed(nu0):
    speed, _ = interior_speed(column(nu0, 20e-6), 4)
    u_st = stokes_speed(20e-6, RHO_S, RHO_F, MU, G)
    assert speed == pytest.approx(u_st * (1 - nu0) ** N, rel=1e-3)


def test_a_step_far_beyond_the_relaxation_time_settles_at_the_same_speed():
    d = 10e-6
    assert relaxation_time(d, RHO_S, MU) < 2e-5
    long_step, m = interior_speed(column(0.2, d, dt=1.0), 5, dt=1.0)
    short_step, _ = interior_speed(column(0.2, d, dt=0.01), 500, dt=0.01)
    assert np.isfinite(m.solids.particles.v).all()
    assert long_step == pytest.approx(short_step, rel=0.01)
    assert long_step == pytest.approx(stokes_speed(d, RHO_S, RHO_F, MU, G) * 0.8 ** N, rel=1e-3)


def test_the_mixture_flux_is_divergence_free_and_the_solids_mass_exact():
    m = column(0.2, 20e-6)
    mass0 = float(m.solids.particles.mass.sum())
    for _ in range(4):
        m.advance(m.stable_dt())
    d = m.diagnostics()
    assert d["mixture_divergence"] < 1e-10
    assert d["solids_mass"] == pytest.approx(mass0, rel=1e-14)
    # nu u_s + (1 - nu) u_f is the projected flux on every face
    ex = m.exchange
    assert np.abs(ex.q).max() < 1e-9 * ex.terminal  # a closed column at rest as a mixture


def test_a_coupled_scene_refuses_grains_lighter_than_the_liquid():
    mat = GranularMaterial(density=900.0, nu_min=0.5, nu_max=0.64)
    wall = Wall("free-slip")
    scene = Scene(name="c", phases=("solids", "fluid"), domain=Domain(W, H, DX), gravity=(0.0, -G), solids=mat,
                  fluid=FluidMaterial(RHO_F, MU), boundaries=Boundaries(wall, wall, wall, wall),
                  blocks=(Block(0.0, W, 0.0, 0.01, 0.1),))
    with pytest.raises(InputError, match="solids.density"):
        CoupledModel(scene, diameter=20e-6)
