"""The fluid model as a twophase Model: contract, exact restart, step limits, isolation, input checks."""
import ast
from pathlib import Path

import numpy as np
import pytest

import cases.lid_driven_cavity as cavity
from cases.settings import resolve
from fluid import FluidBoundaries, FluidModel
from twophase import Boundaries, InputError, Model, StaggeredGrid, Wall
from fluid.material import FluidMaterial

ROOT = Path(__file__).resolve().parents[1]


def small_cavity():
    return cavity.build(resolve(cavity.SETTINGS, {"n_cells": 16, "reynolds": 400.0}))


def test_fluid_model_implements_the_model_contract():
    scene, model = small_cavity()
    assert isinstance(model, Model)
    model.advance(model.stable_dt())
    d = model.diagnostics()
    assert all(isinstance(v, float) and np.isfinite(v) for v in d.values())
    f = model.fields()
    for name, field in f.items():
        assert field.data.shape == model.grid.shape(field.location), name
    assert model.check() is None


def test_restart_from_get_state_is_bit_for_bit():
    scene, a = small_cavity()
    for _ in range(10):
        a.advance(a.stable_dt())
    state = {k: v.copy() for k, v in a.get_state().items()}
    for _ in range(15):
        a.advance(a.stable_dt())
    scene, b = small_cavity()                      # a fresh model, as after reading a checkpoint
    b.set_state(state)
    for _ in range(15):
        b.advance(b.stable_dt())
    assert b.time == a.time and b.steps == a.steps
    for k in ("u", "v", "pressure"):
        assert np.array_equal(getattr(a, k), getattr(b, k)), k


def test_adaptive_step_respects_the_cfl_and_viscous_limits():
    scene, model = small_cavity()
    for _ in range(30):
        dt = model.stable_dt()
        dx, nu = model.grid.dx, model.nu
        speed = max(np.abs(model.u).max(), 1.0) + max(np.abs(model.v).max(), 1.0)   # lid speed 1 m/s
        assert dt * (2 * speed / dx + 4 * nu / dx ** 2) <= model.cfl * (1 + 1e-12)
        model.advance(dt)
    fixed = FluidModel(model.grid, model.material, model.boundaries, dt=1e-3)
    assert fixed.stable_dt() == 1e-3


def test_a_blown_up_state_is_reported():
    scene, model = small_cavity()
    model.u[3, 4] = np.nan
    assert "not finite" in model.check()


def test_fluid_package_imports_only_twophase():
    allowed = {"twophase", "numpy", "numba", "scipy", "pyamg", "__future__", "dataclasses", "math", "time", "typing"}
    for path in (ROOT / "fluid").glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module]
            else:
                continue
            for name in names:
                assert name.split(".")[0] in allowed, f"{path.name} imports {name}"


@pytest.mark.parametrize("walls, message", [
    (dict(left=Wall(kind="friction", friction_deg=20.0)), "not a fluid wall"),
    (dict(bottom=Wall(kind="no-slip", velocity=((0.0, 0.0, 0.1),))), "normal to itself"),
    (dict(top=Wall(kind="free-slip", velocity=((0.0, 1.0, 0.0),))), "free-slip"),
    (dict(left=Wall(kind="inflow", velocity=((0.0, 1.0, 0.0),))), "no side is an outflow"),
])
def test_walls_a_fluid_cannot_have_are_refused(walls, message):
    sides = dict(left=Wall(kind="no-slip"), right=Wall(kind="no-slip"), bottom=Wall(kind="no-slip"),
                 top=Wall(kind="no-slip"))
    sides.update(walls)
    with pytest.raises(InputError, match=message):
        FluidBoundaries.from_scene(Boundaries(**sides))


def test_balanced_inflow_and_outflow_through_a_closed_box_is_accepted():
    bc = Boundaries(Wall(kind="inflow", velocity=((0.0, 1.0, 0.0),)), Wall(kind="inflow", velocity=((0.0, 1.0, 0.0),)),
                    Wall(kind="no-slip"), Wall(kind="no-slip"))
    model = FluidModel(StaggeredGrid(8, 4, 0.25), FluidMaterial(), bc)
    model.advance(model.stable_dt())
    assert model.relative_divergence() < 1e-10
    assert np.allclose(model.u, 1.0, atol=1e-9)
