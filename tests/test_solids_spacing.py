"""The particle-spacing correction (solids/spacing.py): bulk volumes that overlap are moved apart,
by a displacement whose divergence is the overlap, and nothing else changes."""
import numpy as np

from solids.particles import seed_block
from solids.spacing import displace_particles, excess_fill, spacing_displacement
from solids.transfers import closed_walls, particles_to_grid
from twophase.scene import Block

RHO, DX, NX, NY = 2500.0, 0.05, 12, 12


def fill_of(P):
    *_, vc = particles_to_grid(P.x, P.y, P.u, P.v, P.cu, P.cv, P.mass, P.volume(RHO), DX, NX, NY, -1.0, -1.0,
                               closed_walls(NX, NY))
    return vc / DX ** 2


def bed(nu=0.55, depth=0.3):
    return seed_block(Block(0.0, NX * DX, 0.0, depth, nu, (0.0, 0.0)), DX, 2, RHO)


def test_particles_that_tile_the_space_are_left_alone():
    P = bed()
    assert fill_of(P).max() <= 1.0 + 1e-12  # the seeded lattice tiles its cells, walls included
    assert spacing_displacement(fill_of(P), DX, tolerance=0.0) is None


def test_the_displacement_carries_the_overlap_to_the_free_surface():
    """Discrete divergence theorem: the displacement through the faces into free cells (and none
    through the walls) adds up to the overlap's volume, sum max(F - 1, 0) dx^2."""
    fill = np.zeros((NX, NY))
    fill[:, :6] = 1.0
    fill[4:8, 1:3] = 1.3  # an over-filled patch inside a bed whose surface is at row 6
    du, dv = spacing_displacement(fill, DX)
    assert np.all(du[0, :] == 0) and np.all(du[-1, :] == 0) and np.all(dv[:, 0] == 0)  # walls
    out = dv[:, 6].sum() * DX  # through the bed's surface, the only way out
    assert out == np.float64(out) and abs(out - excess_fill(fill, 0.0).sum() * DX * DX) < 1e-12
    assert np.all(dv[:, 6] > 0)  # upwards everywhere along the surface


def test_crowded_particles_are_spread_without_changing_mass_or_packing():
    P = bed()
    c = (0.3, 0.1)
    near = (np.abs(P.x - c[0]) < 0.12) & (P.y < 0.2)
    P.x[near] = c[0] + 0.6 * (P.x[near] - c[0])  # squeeze a patch sideways: overlap up to ~1.6
    mass, nu = P.mass.copy(), P.nu.copy()
    before = fill_of(P).max()
    assert before > 1.3
    for _ in range(6):
        d = spacing_displacement(fill_of(P), DX, tolerance=0.0)
        if d is None:
            break
        displace_particles(P, *d, DX)
    after = fill_of(P).max()
    assert after < 1.0 + 0.25 * (before - 1.0)  # most of the overlap is gone
    assert np.array_equal(P.mass, mass) and np.array_equal(P.nu, nu)
    assert P.x.min() >= 0 and P.x.max() <= NX * DX and P.y.min() >= 0  # nobody pushed through a wall
