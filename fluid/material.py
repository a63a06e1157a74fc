"""The liquid's material: a Newtonian fluid's density and viscosity, checked when it is made.

Registered with the kernel's scene as the material of the ``fluid`` phase, so a scene file's
``[fluid]`` table becomes a :class:`FluidMaterial`.
"""
from __future__ import annotations

from dataclasses import dataclass

from twophase.errors import check_range
from twophase.scene import register_material


@dataclass(frozen=True)
class FluidMaterial:
    """A Newtonian liquid: density (kg/m^3) and dynamic viscosity (Pa s)."""

    density: float = 1000.0
    viscosity: float = 1.0e-3

    def __post_init__(self):
        check_range("fluid.density", self.density, 0, None, lo_open=True, unit="kg/m^3")
        check_range("fluid.viscosity", self.viscosity, 0, None, unit="Pa s")


register_material("fluid", FluidMaterial)
