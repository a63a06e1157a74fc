"""The fluid: incompressible Navier-Stokes on the staggered grid, with a pyamg pressure projection.

Public face::

    FluidModel(grid, material, boundaries, gravity, dt=0, cfl=0.5)   the Model of the fluid alone
    FluidModel.from_scene(scene)
    PressureSolver(grid, beta_u, beta_v, bc)                         div(beta grad p) = f, reusable
    project(u, v, solver, h, p0)                                     the projection step
    FluidBoundaries.from_scene(boundaries)                           the walls as the fluid sees them

One module per concept: material (density, viscosity), boundary (walls), operators (MAC differences), advection (limited fluxes),
diffusion (viscous term), pressure (variable-coefficient Poisson + AMG), projection, timestep, model.
The package imports only ``twophase``.
"""
from .boundary import FluidBoundaries
from .material import FluidMaterial
from .model import FluidModel
from .pressure import PressureSolver
from .projection import project
from .timestep import stable_time_step

__all__ = ["FluidBoundaries", "FluidMaterial", "FluidModel", "PressureSolver", "project", "stable_time_step"]
