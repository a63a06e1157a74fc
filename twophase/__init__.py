"""twophase: solid-liquid two-phase flow of bulk granular material.

This package is the kernel and the public face: the staggered grid, the scene description, the time
loop and the output. It knows no physics package by name.
"""
import os

# The parallel work is in numba kernels; OpenBLAS threads on top of them oversubscribe the cores.
# On the 2-core machine, with one other process running, the passive-earth benchmark took 166 s with
# OpenBLAS's default threads against 136 s with one (measured), and a single vector norm inside the
# solver loop took 6 ms. Set OPENBLAS_NUM_THREADS yourself to override; it only acts if twophase is
# imported before numpy (the command line does so).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from .errors import BlowUpError, InputError, TwophaseError  # noqa: E402
from .grid import StaggeredGrid
from .model import Field, Model
from .scene import Block, Boundaries, Domain, Scene, TimeControl, Wall, register_material

__version__ = "0.1.0"
__all__ = ["BlowUpError", "InputError", "TwophaseError", "StaggeredGrid", "Field", "Model", "Block",
           "Boundaries", "Domain", "Scene", "TimeControl", "Wall", "register_material"]
