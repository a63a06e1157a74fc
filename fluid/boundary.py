"""Boundary conditions of the fluid on the four sides of the MAC grid.

Each side of the rectangle carries one condition, read from the scene's :class:`twophase.Wall`:

============ ======================================== =================================== ==========
kind         normal velocity on the boundary face     tangential velocity (ghost value)   pressure
============ ======================================== =================================== ==========
no-slip      0                                        u_g = 2 U_wall - u_1 (moving lid)   Neumann
free-slip    0                                        u_g = u_1 (no shear stress)         Neumann
inflow       U_n(t), the wall's normal velocity       u_g = 2 U_t(t) - u_1                Neumann
outflow      from the momentum equation + projection  u_g = u_1 (zero normal gradient)    p = 0
periodic     u(0) = u(L)                              wrapped                             periodic
============ ======================================== =================================== ==========

The ghost values sit half a cell outside the wall, so ``(u_g + u_1)/2`` is the wall value: the
no-slip condition is imposed to second order (Ferziger & Peric, *Computational Methods for Fluid
Dynamics*, 3rd ed., section 7.1.5). Normal velocities on wall and inflow faces are prescribed, which
makes the pressure equation Neumann there (Chorin's projection needs no pressure boundary value at
a wall); at an outflow side the pressure is fixed to zero on the boundary face.

A wall of the fluid cannot move normal to itself on a fixed grid, so a no-slip or free-slip wall with
a normal velocity is refused; use ``inflow`` to push fluid through a side. A free-slip wall carries
no traction and so no tangential velocity either.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from twophase.errors import InputError
from twophase.scene import Boundaries, Wall

FLUID_WALL_KINDS = ("no-slip", "free-slip", "inflow", "outflow", "periodic")
SIDES = ("left", "right", "bottom", "top")
GHOSTS = 2
"""Ghost layers around padded velocity arrays: the limited advection stencil reaches two faces."""

# pressure boundary codes shared with the numba kernels of pressure.py and operators.py
NEUMANN, DIRICHLET, PERIODIC = 0, 1, 2
PRESSURE_KINDS = {"neumann": NEUMANN, "dirichlet": DIRICHLET, "periodic": PERIODIC}


def _normal_tangential(side: str, velocity: tuple[float, float]) -> tuple[float, float]:
    """The (normal, tangential) components of a wall velocity (x, y) on ``side``; normal is the
    x-component on left/right and the y-component on bottom/top (positive along the axis)."""
    vx, vy = velocity
    return (vx, vy) if side in ("left", "right") else (vy, vx)


@dataclass(frozen=True)
class FluidBoundaries:
    """The fluid's view of the scene's four walls, checked for what a fluid wall can do."""

    left: Wall
    right: Wall
    bottom: Wall
    top: Wall

    def __post_init__(self):
        for side in SIDES:
            wall = getattr(self, side)
            if wall.kind not in FLUID_WALL_KINDS:
                raise InputError(f"boundaries.{side}.kind = {wall.kind!r} is not a fluid wall: choose one of "
                                 f"{', '.join(FLUID_WALL_KINDS)}")
            rows = wall.velocity
            if wall.kind == "no-slip" and any(_normal_tangential(side, r[1:])[0] != 0.0 for r in rows):
                raise InputError(f"boundaries.{side}: a no-slip fluid wall cannot move normal to itself; "
                                 "give only a tangential velocity, or use kind = 'inflow'")
            if wall.kind == "free-slip" and any(r[1] != 0.0 or r[2] != 0.0 for r in rows):
                raise InputError(f"boundaries.{side}: a free-slip wall carries no velocity; use no-slip for a moving wall")
        if self.has_outflow:
            return
        # closed or periodic domain: the fluid is incompressible, so what flows in must flow out
        times = sorted({r[0] for s in SIDES for r in getattr(self, s).velocity} | {0.0})
        for t in times:
            net = self.net_inflow(t, 1.0, 1.0)
            scale = sum(abs(self.normal_velocity(s, t)) for s in SIDES)
            if abs(net) > 1e-12 * max(scale, 1.0):
                raise InputError(f"the inflows add fluid at t = {t:g} s but no side is an outflow: an "
                                 "incompressible fluid in a closed box cannot take it; make one side 'outflow'")

    @classmethod
    def from_scene(cls, boundaries: Boundaries) -> "FluidBoundaries":
        return cls(boundaries.left, boundaries.right, boundaries.bottom, boundaries.top)

    # --- queries ---------------------------------------------------------------------------
    def kind(self, side: str) -> str:
        return getattr(self, side).kind

    @property
    def periodic_x(self) -> bool:
        return self.left.kind == "periodic"

    @property
    def periodic_y(self) -> bool:
        return self.bottom.kind == "periodic"

    @property
    def has_outflow(self) -> bool:
        return any(self.kind(s) == "outflow" for s in SIDES)

    def pressure_kinds(self) -> dict[str, str]:
        """The pressure condition of each side: neumann, dirichlet (p = 0) or periodic."""
        table = {"no-slip": "neumann", "free-slip": "neumann", "inflow": "neumann",
                 "outflow": "dirichlet", "periodic": "periodic"}
        return {s: table[self.kind(s)] for s in SIDES}

    def normal_velocity(self, side: str, t: float) -> float:
        """The prescribed normal velocity (m/s, along +x or +y) on a wall or inflow side at t (s)."""
        if self.kind(side) != "inflow":
            return 0.0
        return _normal_tangential(side, getattr(self, side).velocity_at(t))[0]

    def tangential_velocity(self, side: str, t: float) -> float:
        """The tangential velocity (m/s, along +y on left/right, +x on bottom/top) at t (s)."""
        if self.kind(side) not in ("no-slip", "inflow"):
            return 0.0
        return _normal_tangential(side, getattr(self, side).velocity_at(t))[1]

    def net_inflow(self, t: float, length_x: float, length_y: float) -> float:
        """Volume flux (m^2/s per unit depth) into the domain through the inflow sides at t (s)."""
        return ((self.normal_velocity("left", t) - self.normal_velocity("right", t)) * length_y
                + (self.normal_velocity("bottom", t) - self.normal_velocity("top", t)) * length_x)

    def max_wall_speed(self, t: float) -> float:
        """The largest prescribed boundary speed (m/s) at t (s), for the CFL limit."""
        return max(max(abs(self.normal_velocity(s, t)), abs(self.tangential_velocity(s, t))) for s in SIDES)

    # --- imposing the conditions -----------------------------------------------------------
    def impose_normal_velocity(self, u: np.ndarray, v: np.ndarray, t: float) -> None:
        """Set the boundary-face normal velocities in place: prescribed on wall and inflow sides,
        copied across a periodic pair, left as computed on an outflow side."""
        for side, arr, index in (("left", u, 0), ("right", u, -1), ("bottom", v, (slice(None), 0)),
                                 ("top", v, (slice(None), -1))):
            kind = self.kind(side)
            if kind in ("no-slip", "free-slip", "inflow"):
                arr[index] = self.normal_velocity(side, t)
        if self.periodic_x:
            u[-1] = u[0]
        if self.periodic_y:
            v[:, -1] = v[:, 0]

    def pad(self, u: np.ndarray, v: np.ndarray, t: float, g: int = GHOSTS) -> tuple[np.ndarray, np.ndarray]:
        """u and v with ``g`` ghost layers on every side, filled from the boundary conditions at t.

        Returns ``ue`` of shape (nx+1+2g, ny+2g) with ``ue[g + i, g + j] = u[i, j]``, and ``ve`` of
        shape (nx+2g, ny+1+2g) likewise; the corners are filled too.
        """
        ue = _pad_component(u, g, self, t, normal_sides=("left", "right"), tangent_sides=("bottom", "top"),
                            normal_axis=0)
        ve = _pad_component(v, g, self, t, normal_sides=("bottom", "top"), tangent_sides=("left", "right"),
                            normal_axis=1)
        return ue, ve


def _pad_component(a, g, bc: FluidBoundaries, t, normal_sides, tangent_sides, normal_axis):
    """Pad one velocity component: along its own axis the boundary faces are on the wall (odd
    reflection about the wall's normal velocity); across, the wall lies half a cell outside the
    first face (ghost values from the tangential condition)."""
    if normal_axis == 1:                     # work on v as if it were u: transpose, pad, transpose back
        a = a.T
    n_face, n_cross = a.shape                # faces along the normal axis, rows across it
    out = np.empty((n_face + 2 * g, n_cross + 2 * g))
    out[g:g + n_face, g:g + n_cross] = a
    low, high = normal_sides
    # along the normal axis: the first and last faces lie on the walls
    for side, sign in ((low, -1), (high, +1)):
        kind = bc.kind(side)
        for k in range(1, g + 1):
            dst = g - k if sign < 0 else g + n_face - 1 + k
            inner = k if sign < 0 else n_face - 1 - k          # mirror image face
            edge = 0 if sign < 0 else n_face - 1               # the boundary face itself
            if kind == "periodic":
                src = n_face - 1 - k if sign < 0 else k
                out[dst, g:g + n_cross] = a[src]
            elif kind == "outflow":
                out[dst, g:g + n_cross] = a[edge]
            else:                                              # walls and inflow: odd about U_n
                out[dst, g:g + n_cross] = 2.0 * bc.normal_velocity(side, t) - a[inner]
    # across: the wall is half a cell beyond the first row; fill all columns (this fills corners)
    low, high = tangent_sides
    for side, sign in ((low, -1), (high, +1)):
        kind = bc.kind(side)
        for k in range(1, g + 1):
            dst = g - k if sign < 0 else g + n_cross - 1 + k
            inner = g + k - 1 if sign < 0 else g + n_cross - k    # mirror image row
            if kind == "periodic":
                src = g + n_cross - k if sign < 0 else g + k - 1
                out[:, dst] = out[:, src]
            elif kind == "outflow":
                out[:, dst] = out[:, g if sign < 0 else g + n_cross - 1]
            elif kind == "free-slip":
                out[:, dst] = out[:, inner]
            else:                                                 # no-slip and inflow
                out[:, dst] = 2.0 * bc.tangential_velocity(side, t) - out[:, inner]
    return out.T if normal_axis == 1 else out
