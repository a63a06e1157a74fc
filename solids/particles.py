"""The solids particles: the Lagrangian carriers of mass, velocity and solids fraction.

As in the report (section 2.2, after Sulsky, Zhou & Schreyer 1995) the particles are moving points
that hold the material: each carries a fixed mass m_p (kg per unit depth), its solids fraction
nu_p, its velocity and the APIC affine velocity gradient. The continuity equation is solved on the
particles,

    D nu_p / Dt = -nu_p (div v)_p     =>    nu_p <- nu_p exp(-dt (div v)_p),

exactly for a constant divergence over the step, so nu_p stays positive. Its bulk volume is
V_p = m_p / (rho_s nu_p). Total mass is the sum of the fixed m_p: it changes only when a particle
leaves through an outflow boundary (or enters through a feed).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Particles:
    """Structure of arrays. x, y (m); u, v (m/s); cu, cv (n, 2): APIC gradients (1/s);
    mass (kg per unit depth); nu: solids fraction."""

    x: np.ndarray
    y: np.ndarray
    u: np.ndarray
    v: np.ndarray
    cu: np.ndarray
    cv: np.ndarray
    mass: np.ndarray
    nu: np.ndarray

    FIELDS = ("x", "y", "u", "v", "cu", "cv", "mass", "nu")

    @property
    def count(self) -> int:
        return self.x.shape[0]

    def volume(self, density: float) -> np.ndarray:
        """Bulk volume per unit depth V_p = m_p / (rho_s nu_p) (m^2)."""
        return self.mass / (density * self.nu)

    def keep(self, mask: np.ndarray) -> "Particles":
        """The particles where mask is true (the others leave the domain)."""
        return Particles(*(getattr(self, f)[mask] for f in self.FIELDS))

    def append(self, other: "Particles") -> "Particles":
        return Particles(*(np.concatenate([getattr(self, f), getattr(other, f)]) for f in self.FIELDS))

    def copy(self) -> "Particles":
        return Particles(*(getattr(self, f).copy() for f in self.FIELDS))

    def as_dict(self) -> dict:
        return {f: getattr(self, f) for f in self.FIELDS}

    @classmethod
    def from_dict(cls, d) -> "Particles":
        return cls(*(np.array(d[f], dtype=np.float64) for f in cls.FIELDS))

    @classmethod
    def empty(cls) -> "Particles":
        z = np.zeros(0)
        return cls(z, z.copy(), z.copy(), z.copy(), np.zeros((0, 2)), np.zeros((0, 2)), z.copy(), z.copy())


def seed_block(block, dx: float, per_side: int, density: float) -> Particles:
    """Particles filling ``block`` (twophase.scene.Block) on a regular lattice of per_side x per_side
    per grid cell; each holds the mass rho_s nu (dx/per_side)^2 of its share of the block."""
    h = dx / per_side
    nx = max(int(round((block.x1 - block.x0) / h)), 1)
    ny = max(int(round((block.y1 - block.y0) / h)), 1)
    hx = (block.x1 - block.x0) / nx
    hy = (block.y1 - block.y0) / ny
    xs = block.x0 + (np.arange(nx) + 0.5) * hx
    ys = block.y0 + (np.arange(ny) + 0.5) * hy
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    n = X.size
    nu = np.full(n, block.nu)
    return Particles(X.ravel().copy(), Y.ravel().copy(), np.full(n, block.velocity[0]), np.full(n, block.velocity[1]),
                     np.zeros((n, 2)), np.zeros((n, 2)), density * nu * hx * hy, nu)
