"""The implicit creeping-flow step of a variable-density fluid (fluid/variable_density.py): a
stratified fluid at rest stays at rest with its hydrostatic pressure, at a step 30 times its
buoyancy period; the backward-Euler viscous step damps a shear mode by exactly 1/(1 + nu lambda dt)
with the five-point Laplacian's eigenvalue lambda, at a step 100 times the explicit limit."""
import numpy as np
import pytest

from fluid.variable_density import VariableDensityFlow
from twophase.grid import StaggeredGrid
from twophase.scene import Boundaries, Wall

G = 9.81


def faces(rho_cells):
    ru = np.vstack([rho_cells[:1], 0.5 * (rho_cells[1:] + rho_cells[:-1]), rho_cells[-1:]])
    rv = np.hstack([rho_cells[:, :1], 0.5 * (rho_cells[:, 1:] + rho_cells[:, :-1]), rho_cells[:, -1:]])
    return ru, rv


def test_a_stratified_fluid_at_rest_stays_at_rest_with_its_hydrostatic_pressure():
    g = StaggeredGrid(6, 40, 0.001)
    wall = Wall("free-slip")
    flow = VariableDensityFlow(g, Boundaries(wall, wall, wall, wall), 1e-3)
    y = (np.arange(40) + 0.5) * 0.001
    rho = np.tile(1000.0 + 165.0 / (1.0 + np.exp((y - 0.03) / 0.001)), (6, 1))  # a settling interface
    ru, rv = faces(rho)
    N = np.sqrt(G * 165.0 / 0.004 / 1000.0)  # the interface's buoyancy frequency, about 6 rad/s
    dt = 30 * 2 * np.pi / N
    u, v, p = flow.step(g.zeros("u"), g.zeros("v"), ru, rv, 0 * ru, 0 * rv, (0.0, -G), dt, rho_cells=rho)
    assert max(np.abs(u).max(), np.abs(v).max()) < 1e-12
    assert np.diff(p, axis=1) / g.dx == pytest.approx(-G * rv[:, 1:-1], rel=1e-12)
    assert np.abs(np.diff(p, axis=0)).max() < 1e-9


def test_the_viscous_step_is_backward_euler_with_the_discrete_eigenvalue():
    nx, ny, dx = 4, 32, 1.0 / 32
    g = StaggeredGrid(nx, ny, dx)
    per, wall = Wall("periodic"), Wall("free-slip")
    mu, rho = 1e-3, 1000.0
    flow = VariableDensityFlow(g, Boundaries(per, per, wall, wall), mu)
    y = (np.arange(ny) + 0.5) * dx
    u0 = np.tile(np.cos(np.pi * y), (nx + 1, 1))  # the slowest shear mode between free-slip walls
    lam = 4.0 / dx ** 2 * np.sin(np.pi * dx / 2.0) ** 2
    dt = 100 * dx ** 2 / (4 * mu / rho)
    ones_u, ones_v = np.full(g.shape("u"), rho), np.full(g.shape("v"), rho)
    u, v, _ = flow.step(u0, g.zeros("v"), ones_u, ones_v, 0 * ones_u, 0 * ones_v, (0.0, 0.0), dt)
    assert u == pytest.approx(u0 / (1.0 + mu / rho * lam * dt), rel=1e-9, abs=1e-12)
    assert np.abs(v).max() < 1e-12
