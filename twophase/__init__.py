"""twophase: solid-liquid two-phase flow of bulk granular material.

This package is the kernel and the public face: the staggered grid, the scene description, the time
loop and the output. It knows no physics package by name.
"""
from .errors import BlowUpError, InputError, TwophaseError
from .grid import StaggeredGrid
from .model import Field, Model
from .scene import (Block, Boundaries, Domain, FluidMaterial, GranularMaterial, Scene, TimeControl,
                    Wall)

__version__ = "0.1.0"
__all__ = ["BlowUpError", "InputError", "TwophaseError", "StaggeredGrid", "Field", "Model", "Block",
           "Boundaries", "Domain", "FluidMaterial", "GranularMaterial", "Scene", "TimeControl", "Wall"]
