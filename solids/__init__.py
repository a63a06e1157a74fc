"""The granular solids: a PIC solver with the frictional stress model of Srivastava & Sundaresan
(2003) as used in NRC report CHC-PR-072. Imports only ``twophase``.
"""
from .material import GranularMaterial

__all__ = ["GranularMaterial"]
