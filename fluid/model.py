"""The fluid alone: incompressible Navier-Stokes on the MAC grid, as a :class:`twophase.Model`.

    du/dt + div(u u) = -grad p / rho + nu lap u + g,        div u = 0

The step is the method of lines with the strong-stability-preserving Runge-Kutta method of order 2
(Heun; Shu & Osher 1988), each stage projected (Brown, Cortez & Minion 2001):

    L(u)      = -div(u u) + nu lap u + g                    advection.py, diffusion.py
    u(1)      = P[ u(n) + dt L(u(n)) ]                      pressure p1 over dt
    u(n+1)    = P[ (u(n) + u(1) + dt L(u(1))) / 2 ]         pressure p2 over dt/2

where P is the projection of projection.py. Because P is linear and leaves a divergence-free field
alone, this is SSP-RK2 applied to the projected equation du/dt = P L(u): second order in time for
the velocity, and every stage is divergence-free to the solver tolerance. The step's pressure is
u(n+1) = u(n) + dt/2 [L(u(n)) + L(u(1))] - dt grad((p1 + p2)/2)/rho, so ``pressure`` is (p1 + p2)/2.

The pressure coefficient is beta = 1/rho on every face and does not depend on dt, so the AMG
hierarchy is built once for the whole run. Wall and inflow velocities are taken at the start of a
stage's tendency and at the end time of the stage for the boundary faces.
"""
from __future__ import annotations

import math

import numpy as np

from twophase.grid import StaggeredGrid
from twophase.model import NO_SOLVE, Field, SolverStatus
from twophase.scene import Scene

from .advection import momentum_advection
from .boundary import GHOSTS, FluidBoundaries
from .diffusion import viscous_acceleration
from .material import FluidMaterial
from .operators import divergence_cell, vorticity_node
from .pressure import PressureSolver
from .projection import DIVERGENCE_TOL, project
from .timestep import stable_time_step


def _face_weights(n_faces: int, periodic: bool) -> np.ndarray:
    """Weights of the faces along one axis in a volume sum: half on the boundary faces, and a
    periodic pair counted once."""
    w = np.ones(n_faces)
    if periodic:
        w[-1] = 0.0
    else:
        w[0] = w[-1] = 0.5
    return w


class FluidModel:
    """Incompressible Newtonian fluid on ``grid``; implements twophase.model.Model.

    grid          the StaggeredGrid
    material      FluidMaterial (density kg/m^3, dynamic viscosity Pa s)
    boundaries    FluidBoundaries (or a twophase.Boundaries, converted)
    gravity       body acceleration (g_x, g_y) in m/s^2
    dt            fixed step (s), or 0 for the adaptive step of timestep.py
    cfl           fraction 0 < cfl <= 1 of the stable step used when adaptive
    amg           "ruge-stuben" or "smoothed-aggregation" for the pressure hierarchy
    max_dt        the step (s) taken when nothing limits it (fluid at rest, no viscosity)
    """

    def __init__(self, grid: StaggeredGrid, material: FluidMaterial, boundaries, gravity=(0.0, 0.0), *,
                 dt: float = 0.0, cfl: float = 0.5, amg: str = "ruge-stuben", max_dt: float = math.inf,
                 divergence_tol: float = DIVERGENCE_TOL):
        if not isinstance(boundaries, FluidBoundaries):
            boundaries = FluidBoundaries.from_scene(boundaries)
        self.grid = grid
        self.material = material
        self.boundaries = boundaries
        self.gravity = (float(gravity[0]), float(gravity[1]))
        self.fixed_dt = float(dt)
        self.cfl = float(cfl)
        self.max_dt = float(max_dt)
        self.divergence_tol = float(divergence_tol)
        self.nu = material.viscosity / material.density
        self.time = 0.0
        self.steps = 0
        self.u = grid.zeros("u")
        self.v = grid.zeros("v")
        self.pressure = grid.zeros("cell")
        self.pressure_iterations = 0
        self._status = NO_SOLVE  # how the last advance()'s pressure solves ended
        beta = 1.0 / material.density
        self.pressure_solver = PressureSolver(grid, np.full(grid.shape("u"), beta), np.full(grid.shape("v"), beta),
                                              boundaries.pressure_kinds(), amg=amg)
        self._wu = _face_weights(grid.nx + 1, boundaries.periodic_x)[:, None] * np.ones((1, grid.ny))
        self._wv = np.ones((grid.nx, 1)) * _face_weights(grid.ny + 1, boundaries.periodic_y)[None, :]

    @classmethod
    def from_scene(cls, scene: Scene, **options) -> "FluidModel":
        """The fluid model of a scene that names the fluid phase (its grid, fluid, boundaries,
        gravity and time control)."""
        if not scene.has("fluid"):
            raise ValueError(f"scene {scene.name!r} has no fluid phase")
        options.setdefault("dt", scene.time.dt)
        options.setdefault("cfl", scene.time.cfl)
        options.setdefault("max_dt", scene.time.end_time)
        return cls(scene.grid(), scene.fluid, scene.boundaries, scene.gravity, **options)

    # --- initial state -------------------------------------------------------------------------
    def set_velocity(self, u: np.ndarray, v: np.ndarray, project_it: bool = True) -> None:
        """Set the face velocities (m/s); the boundary conditions are imposed and, unless
        ``project_it`` is False, the field is projected to be divergence-free."""
        u = np.array(u, dtype=np.float64, copy=True)
        v = np.array(v, dtype=np.float64, copy=True)
        if u.shape != self.grid.shape("u") or v.shape != self.grid.shape("v"):
            raise ValueError(f"u must have shape {self.grid.shape('u')} and v {self.grid.shape('v')}")
        self.boundaries.impose_normal_velocity(u, v, self.time)
        if project_it:
            project(u, v, self.pressure_solver, 1.0, None, divergence_tol=self.divergence_tol)
        self.u, self.v = u, v

    # --- the step -------------------------------------------------------------------------------
    def tendency(self, u: np.ndarray, v: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
        """L(u) = -div(u u) + nu lap u + g on the faces (m/s^2), with the boundary values at t."""
        ue, ve = self.boundaries.pad(u, v, t, GHOSTS)
        au, av = momentum_advection(ue, ve, GHOSTS, self.grid.dx)
        if self.nu > 0.0:
            du, dv = viscous_acceleration(ue, ve, GHOSTS, self.nu, self.grid.dx)
            au += du
            av += dv
        au += self.gravity[0]
        av += self.gravity[1]
        return au, av

    def _project(self, u, v, h, p0):
        p = project(u, v, self.pressure_solver, h, p0, divergence_tol=self.divergence_tol)
        ps = self.pressure_solver
        self.pressure_iterations += ps.last_iterations
        self._status = self._status.then(ps.last_iterations, ps.last_residual, ps.converged)
        return p

    def solver_status(self) -> SolverStatus:
        """How the pressure solves of the last advance() ended: the most CG iterations of a stage, the
        largest relative residual, and whether both converged (twophase.model.SolverStatus)."""
        return self._status

    def stable_dt(self) -> float:
        """The fixed step if one was given, else the CFL and viscous limit of timestep.py (s)."""
        if self.fixed_dt > 0.0:
            return self.fixed_dt
        wall = self.boundaries.max_wall_speed(self.time)
        max_u = max(np.abs(self.u).max(), wall)
        max_v = max(np.abs(self.v).max(), wall)
        return stable_time_step(max_u, max_v, self.nu, self.grid.dx, self.cfl, fallback=self.max_dt)

    def advance(self, dt: float) -> None:
        """One SSP-RK2 step of dt (s), each stage projected (see the module docstring)."""
        if not (dt > 0.0 and math.isfinite(dt)):
            raise ValueError(f"dt must be a positive number of seconds, got {dt!r}")
        t0, t1 = self.time, self.time + dt
        bc = self.boundaries
        self.pressure_iterations = 0
        self._status = NO_SOLVE
        au, av = self.tendency(self.u, self.v, t0)
        u1 = self.u + dt * au
        v1 = self.v + dt * av
        bc.impose_normal_velocity(u1, v1, t1)
        p1 = self._project(u1, v1, dt, self.pressure)
        au, av = self.tendency(u1, v1, t1)
        u2 = 0.5 * (self.u + u1 + dt * au)
        v2 = 0.5 * (self.v + v1 + dt * av)
        bc.impose_normal_velocity(u2, v2, t1)
        p2 = self._project(u2, v2, 0.5 * dt, p1)
        self.u, self.v = u2, v2
        self.pressure = 0.5 * (p1 + p2)
        self.time = t1
        self.steps += 1

    # --- what the loop records -------------------------------------------------------------------
    def kinetic_energy(self) -> float:
        """0.5 rho integral |u|^2 dA (J/m, per unit depth), each face with its control area."""
        s = float(np.sum(self._wu * self.u ** 2) + np.sum(self._wv * self.v ** 2))
        return 0.5 * self.material.density * s * self.grid.cell_volume

    def divergence(self) -> np.ndarray:
        """The cell divergence (1/s) of the current velocity."""
        return divergence_cell(self.u, self.v, self.grid.dx)

    def relative_divergence(self) -> float:
        """max|div u| dx / max|u| (dimensionless; 0 for fluid at rest)."""
        scale = max(np.abs(self.u).max(), np.abs(self.v).max())
        if scale == 0.0:
            return 0.0
        return float(np.abs(self.divergence()).max() * self.grid.dx / scale)

    def vorticity(self) -> np.ndarray:
        """dv/dx - du/dy at the nodes (1/s), wall values from the boundary conditions."""
        ue, ve = self.boundaries.pad(self.u, self.v, self.time, GHOSTS)
        return vorticity_node(ue, ve, GHOSTS, self.grid.dx)

    def cell_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """Velocity components averaged to the cell centres (m/s)."""
        return 0.5 * (self.u[1:] + self.u[:-1]), 0.5 * (self.v[:, 1:] + self.v[:, :-1])

    def diagnostics(self) -> dict[str, float]:
        return {
            "kinetic_energy": self.kinetic_energy(),
            "max_speed": float(np.hypot(*self.cell_velocity()).max()),
            "relative_divergence": self.relative_divergence(),
            "pressure_iterations": float(self.pressure_iterations),
            "amg_builds": float(self.pressure_solver.builds),
        }

    def fields(self) -> dict[str, Field]:
        uc, vc = self.cell_velocity()
        return {
            "u": Field(self.u.copy(), "u", "m/s"),
            "v": Field(self.v.copy(), "v", "m/s"),
            "pressure": Field(self.pressure.copy(), "cell", "Pa"),
            "speed": Field(np.hypot(uc, vc), "cell", "m/s"),
            "vorticity": Field(self.vorticity(), "node", "1/s"),
        }

    def check(self) -> str | None:
        for name, arr, loc in (("u", self.u, "u"), ("v", self.v, "v"), ("pressure", self.pressure, "cell")):
            bad = ~np.isfinite(arr)
            if bad.any():
                i, j = np.argwhere(bad)[0]
                x, y = self.grid.axes(loc)
                return (f"fluid {name} is not finite at t = {self.time:g} s, ({x[i]:.4g}, {y[j]:.4g}) m: the step "
                        f"is probably above the stable one (fixed dt = {self.fixed_dt:g} s, cfl = {self.cfl:g})")
        if not self.pressure_solver.converged:
            return (f"fluid pressure solve did not converge at t = {self.time:g} s (relative residual "
                    f"{self.pressure_solver.last_residual:.2e}): check the boundaries (a closed box with net inflow?)")
        return None

    def get_state(self) -> dict[str, np.ndarray]:
        return {"u": self.u.copy(), "v": self.v.copy(), "pressure": self.pressure.copy(),
                "time": np.array(self.time), "steps": np.array(self.steps)}

    def set_state(self, state: dict[str, np.ndarray]) -> None:
        for name, loc in (("u", "u"), ("v", "v"), ("pressure", "cell")):
            if np.shape(state[name]) != self.grid.shape(loc):
                raise ValueError(f"state {name} has shape {np.shape(state[name])}, expected {self.grid.shape(loc)}")
        self.u = np.array(state["u"], dtype=np.float64, copy=True)
        self.v = np.array(state["v"], dtype=np.float64, copy=True)
        self.pressure = np.array(state["pressure"], dtype=np.float64, copy=True)
        self.time = float(state["time"])
        self.steps = int(state["steps"])
