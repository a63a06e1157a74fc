"""The variable-coefficient pressure equation, its AMG hierarchy cache, and the projection."""
import numpy as np
import pytest

from fluid import FluidBoundaries, PressureSolver, project
from fluid.operators import divergence_cell
from twophase import Boundaries, StaggeredGrid, Wall

PI = np.pi


def beta(x, y):
    """A smooth coefficient varying by a factor 3 over the unit square."""
    return 1.0 + 0.5 * np.sin(2 * PI * x) * np.cos(2 * PI * y)


# manufactured solutions on [0, 1]^2: p, dp/dx, dp/dy for each kind of boundary
SOLUTIONS = {
    "dirichlet": (lambda x, y: np.sin(PI * x) * np.sin(PI * y),           # p = 0 on the boundary
                  lambda x, y: PI * np.cos(PI * x) * np.sin(PI * y),
                  lambda x, y: PI * np.sin(PI * x) * np.cos(PI * y)),
    "neumann": (lambda x, y: np.cos(PI * x) * np.cos(PI * y),             # dp/dn = 0 on the boundary
                lambda x, y: -PI * np.sin(PI * x) * np.cos(PI * y),
                lambda x, y: -PI * np.cos(PI * x) * np.sin(PI * y)),
    "periodic": (lambda x, y: np.sin(2 * PI * x) * np.cos(2 * PI * y),
                 lambda x, y: 2 * PI * np.cos(2 * PI * x) * np.cos(2 * PI * y),
                 lambda x, y: -2 * PI * np.sin(2 * PI * x) * np.sin(2 * PI * y)),
}


def manufactured_error(kind, n):
    grid = StaggeredGrid(n, n, 1.0 / n)
    p, px, py = SOLUTIONS[kind]
    h = 1e-5

    def rhs(x, y):  # div(beta grad p), by central differences of the exact flux (error ~1e-10)
        fx = lambda a, b: beta(a, b) * px(a, b)
        fy = lambda a, b: beta(a, b) * py(a, b)
        return (fx(x + h, y) - fx(x - h, y) + fy(x, y + h) - fy(x, y - h)) / (2 * h)

    solver = PressureSolver(grid, beta(*grid.coordinates("u")), beta(*grid.coordinates("v")),
                            {s: kind for s in ("left", "right", "bottom", "top")})
    X, Y = grid.coordinates("cell")
    computed = solver.solve(rhs(X, Y), rtol=1e-12)
    assert solver.converged and solver.last_residual < 1e-11
    exact = p(X, Y)
    if solver.singular:          # all-Neumann or periodic: p is defined up to a constant
        assert kind != "dirichlet"
        exact = exact - exact.mean()
        assert abs(computed.mean()) < 1e-12
    return np.abs(computed - exact).max()


@pytest.mark.parametrize("kind", ["dirichlet", "neumann", "periodic"])
def test_variable_coefficient_solve_converges_at_second_order(kind):
    errors = [manufactured_error(kind, n) for n in (16, 32, 64)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] < 2e-3
    assert orders.min() > 1.9, (errors, orders)


def test_operator_is_symmetric_and_conserves_flux():
    grid = StaggeredGrid(12, 9, 0.1)
    rng = np.random.default_rng(1)
    bu, bv = rng.uniform(0.5, 2, grid.shape("u")), rng.uniform(0.5, 2, grid.shape("v"))
    for bc in ({"left": "neumann", "right": "dirichlet", "bottom": "neumann", "top": "neumann"},
               {"left": "periodic", "right": "periodic", "bottom": "neumann", "top": "dirichlet"}):
        A = PressureSolver(grid, bu, bv, bc).matrix
        assert abs(A - A.T).max() < 1e-12
    A = PressureSolver(grid, bu, bv, {s: "neumann" for s in ("left", "right", "bottom", "top")}).matrix
    assert np.abs(A @ np.ones(A.shape[0])).max() < 1e-9     # no flux leaves a closed box


def test_hierarchy_is_reused_while_beta_is_unchanged_and_rebuilt_when_it_changes():
    grid = StaggeredGrid(32, 32, 1.0 / 32)
    bu, bv = beta(*grid.coordinates("u")), beta(*grid.coordinates("v"))
    solver = PressureSolver(grid, bu, bv, {s: "neumann" for s in ("left", "right", "bottom", "top")})
    first = solver.hierarchy
    assert solver.builds == 1
    assert solver.set_coefficients(bu.copy(), bv.copy()) is False
    assert solver.builds == 1 and solver.hierarchy is first
    bu2 = bu.copy()
    bu2[10, 10] *= 1.5                                    # one face changes: the operator changes
    assert solver.set_coefficients(bu2, bv) is True
    assert solver.builds == 2 and solver.hierarchy is not first
    # the rebuilt hierarchy solves the new operator
    rhs = np.random.default_rng(0).standard_normal(grid.shape("cell"))
    p = solver.solve(rhs, rtol=1e-10)
    r = solver.apply(p) - (rhs - rhs.mean())
    assert np.linalg.norm(r) < 1e-9 * np.linalg.norm(rhs)



def test_a_warm_start_farther_than_zero_does_not_stop_the_solve_short():
    """CG reaches an accuracy relative to its first residual. A column whose lower half is a bed
    (coefficients 3e5 times smaller, as the buoyancy's restoring term makes them), a small right-hand
    side, and a guess a pressure offset of order 1 Pa off (a warm start from a step with another
    hydrostatic part): the solve still meets rtol relative to the right-hand side, as it does from 0."""
    grid = StaggeredGrid(5, 60, 1e-3)
    X, Y = grid.coordinates("u")
    bu = np.where(Y < 0.03, 3e-9, 1e-3)
    X, Y = grid.coordinates("v")
    bv = np.where(Y < 0.03, 3e-9, 1e-3)
    solver = PressureSolver(grid, bu, bv, {s: "neumann" for s in ("left", "right", "bottom", "top")})
    rhs = 1e-7 * np.random.default_rng(3).standard_normal(grid.shape("cell"))
    rhs[:, :30] = 0.0                                             # the flow is in the suspension above
    rhs[:, 30:] -= rhs[:, 30:].mean()
    far = np.cumsum(np.ones(grid.shape("cell")), axis=1)          # 1 Pa per cell upwards
    for guess in (None, far):
        p = solver.solve(rhs, guess, rtol=1e-10)
        assert solver.converged
        assert np.linalg.norm(solver.apply(p) - rhs) <= 1e-10 * np.linalg.norm(rhs)

BOXES = {
    "closed": Boundaries(Wall(kind="no-slip"), Wall(kind="free-slip"), Wall(kind="no-slip"),
                         Wall(kind="no-slip", velocity=((0.0, 1.0, 0.0),))),
    "channel": Boundaries(Wall(kind="inflow", velocity=((0.0, 0.7, 0.1),)), Wall(kind="outflow"),
                          Wall(kind="no-slip"), Wall(kind="free-slip")),
    "periodic": Boundaries(Wall(kind="periodic"), Wall(kind="periodic"), Wall(kind="periodic"),
                           Wall(kind="periodic")),
    "half-periodic": Boundaries(Wall(kind="periodic"), Wall(kind="periodic"), Wall(kind="outflow"),
                                Wall(kind="no-slip")),
}


@pytest.mark.parametrize("box", list(BOXES))
def test_projection_leaves_a_divergence_at_round_off(box):
    grid = StaggeredGrid(64, 48, 1.0 / 64)
    bc = FluidBoundaries.from_scene(BOXES[box])
    rng = np.random.default_rng(2)
    u, v = rng.standard_normal(grid.shape("u")), rng.standard_normal(grid.shape("v"))
    bc.impose_normal_velocity(u, v, 0.0)
    X, Y = grid.coordinates("u")
    bu = 1e-3 * (1.0 + 0.9 * np.sin(7 * X) * np.cos(5 * Y))       # variable, as in the coupled mode
    bu = np.where(np.isclose(X, 0.0), bu[-1:], bu) if bc.periodic_x else bu
    bv = np.full(grid.shape("v"), 1e-3)
    solver = PressureSolver(grid, bu, bv, bc.pressure_kinds())
    u_in, v_in = u.copy(), v.copy()
    project(u, v, solver, 0.01)
    div = divergence_cell(u, v, grid.dx)
    assert np.abs(div).max() * grid.dx / max(np.abs(u).max(), np.abs(v).max()) < 1e-10
    # prescribed normal velocities (walls, inflow) are untouched by the projection
    faces = {"left": (u_in[0], u[0]), "right": (u_in[-1], u[-1]), "bottom": (v_in[:, 0], v[:, 0]),
             "top": (v_in[:, -1], v[:, -1])}
    for side, (before, after) in faces.items():
        if bc.kind(side) in ("no-slip", "free-slip", "inflow"):
            assert np.array_equal(before, after)
