"""The fluid solver against exact and reference flows (Taylor & Green 1937, plane Poiseuille flow, Ghia et al. 1982)."""
import math

import numpy as np
import pytest

import cases.lid_driven_cavity as cavity
import cases.poiseuille as poiseuille
import cases.taylor_green as taylor_green
from cases.settings import resolve
from fluid import FluidModel
from twophase import Boundaries, StaggeredGrid, Wall
from fluid.material import FluidMaterial


def run_to(model, end_time):
    while model.time < end_time * (1 - 1e-12):
        model.advance(min(model.stable_dt(), end_time - model.time))
    return model


def taylor_green_error(n, end_time=1.0):
    """rms velocity error over the exact amplitude after end_time, Re = 100."""
    values = resolve(taylor_green.SETTINGS, {"n_cells": n})
    scene, model = taylor_green.build(values)
    run_to(model, end_time)
    return taylor_green.extra_series(model, values)["velocity_error"], model


def test_taylor_green_velocity_error_converges_at_second_order():
    errors = [taylor_green_error(n)[0] for n in (16, 32, 64)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] < 2e-4
    assert orders.min() >= 1.8, (errors, orders)


def test_taylor_green_decays_as_exp_minus_two_nu_t():
    values = resolve(taylor_green.SETTINGS, {"n_cells": 64})
    scene, model = taylor_green.build(values)
    a0 = taylor_green.extra_series(model, values)["amplitude"]
    run_to(model, 1.0)
    a = taylor_green.extra_series(model, values)["amplitude"]
    rate = -math.log(a / a0) / model.time
    assert rate == pytest.approx(2 * model.nu, rel=0.01)
    assert model.relative_divergence() < 1e-10
    assert model.pressure_solver.builds == 1          # dt adapted, the operator (1/rho) did not


def test_poiseuille_centre_speed_is_g_h2_over_8_mu():
    values = resolve(poiseuille.SETTINGS, {"n_cells": 32})
    scene, model = poiseuille.build(values)
    run_to(model, values["end_time"])
    exact = values["pressure_gradient"] * values["height"] ** 2 / (8 * values["viscosity"])
    assert poiseuille.centre_speed(model) == pytest.approx(exact, rel=0.005)
    assert poiseuille.extra_series(model, values)["profile_error"] < 0.005   # the whole parabola
    assert np.abs(model.v).max() < 1e-12 * exact                  # no cross flow


def test_fluid_at_rest_under_gravity_stays_at_rest_with_hydrostatic_pressure():
    grid = StaggeredGrid(8, 16, 0.05)
    walls = Boundaries(*(Wall(kind="no-slip") for _ in range(4)))
    model = FluidModel(grid, FluidMaterial(1000.0, 1e-3), walls, gravity=(0.0, -9.81))
    for _ in range(5):
        model.advance(0.01)
    assert max(np.abs(model.u).max(), np.abs(model.v).max()) < 1e-12
    dpdy = np.diff(model.pressure, axis=1) / grid.dx
    assert np.allclose(dpdy, -1000.0 * 9.81, rtol=1e-9)


def test_uniform_inflow_between_free_slip_walls_leaves_unchanged_through_the_outflow():
    grid = StaggeredGrid(24, 8, 0.125)
    U = 0.3
    bc = Boundaries(Wall(kind="inflow", velocity=((0.0, U, 0.0),)), Wall(kind="outflow"),
                    Wall(kind="free-slip"), Wall(kind="free-slip"))
    model = FluidModel(grid, FluidMaterial(1000.0, 1.0), bc)
    run_to(model, 20.0)                                 # from rest: the inflow sets everything moving
    assert np.allclose(model.u, U, rtol=0, atol=1e-9 * U)
    assert np.abs(model.v).max() < 1e-9 * U
    assert np.abs(model.pressure).max() < 1e-6


def test_channel_inflow_develops_a_parabola_and_what_enters_leaves():
    grid = StaggeredGrid(48, 12, 1.0 / 12)
    U = 0.01
    bc = Boundaries(Wall(kind="inflow", velocity=((0.0, U, 0.0),)), Wall(kind="outflow"),
                    Wall(kind="no-slip"), Wall(kind="no-slip"))
    model = FluidModel(grid, FluidMaterial(1.0, 0.01), bc)   # Re = U h / nu = 1: develops within ~h
    run_to(model, 40.0)
    inflow, outflow = model.u[0].sum() * grid.dx, model.u[-1].sum() * grid.dx
    assert outflow == pytest.approx(inflow, rel=1e-10)
    # the fully developed profile has its peak at 1.5 times the mean speed
    u_out = model.u[-1]
    peak = 0.5 * (u_out[5] + u_out[6])
    assert peak / U == pytest.approx(1.5, rel=0.02)


def test_lid_driven_cavity_matches_ghia_at_re_100():
    values = resolve(cavity.SETTINGS, {"n_cells": 24, "reynolds": 100.0})
    scene, model = cavity.build(values)
    run_to(model, 8.0)
    s = cavity.extra_series(model, values)
    assert s["min_u_centre"] == pytest.approx(-0.21090, rel=0.05)   # Ghia et al. 1982, Table I
    assert s["max_v_centre"] == pytest.approx(0.17527, rel=0.05)    # Table II
    assert s["min_v_centre"] == pytest.approx(-0.24533, rel=0.05)
    assert model.relative_divergence() < 1e-10
