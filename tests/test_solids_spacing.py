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


def test_a_stress_free_over_filled_cell_takes_its_overlap_by_packing_loosest_first():
    """Rule 4 of solids/packing.py: in an over-filled cell that carries no stress the particles lying
    in it lose exactly the cell's overlap (F_c - 1 - tolerance) V_cell of bulk volume, the loosest
    first and none past nu_max; mass, positions and every stressed cell's particles are untouched."""
    from solids.packing import compact_stress_free_overfill
    from twophase.grid import StaggeredGrid

    g, nu_max, tol = StaggeredGrid(NX, NY, DX), 0.64, 0.02
    P = bed(nu=0.401)
    corner = (P.y < DX) & ((P.x < DX) | (P.x > (NX - 1) * DX)) & (P.x % DX < 0.5 * DX)
    extra = P.keep(corner)  # half a cell's grains again, pressed into each bottom corner cell
    extra.y += 0.1 * DX
    extra.nu[:] = 0.2 + 0.3 * np.arange(extra.count) / extra.count  # of mixed packings, some denser
    P = P.append(extra)
    stress_free = np.ones(NX * NY, bool)
    stress_free[(NX - 1) * NY:] = False  # the right-hand column carries stress
    F = fill_of(P)
    ic, jc = g.cell_of(P.x, P.y)
    cell = ic * NY + jc
    overlap = excess_fill(F, tol).ravel() * DX * DX
    held = np.bincount(cell, weights=P.volume(RHO), minlength=NX * NY)
    x, y, mass, nu = P.x.copy(), P.y.copy(), P.mass.copy(), P.nu.copy()
    assert (overlap[stress_free] > 0).sum() >= 2 and (overlap[~stress_free] > 0).any()

    assert compact_stress_free_overfill(P, F, g, stress_free, RHO, nu_max, tol) >= 2
    after = np.bincount(cell, weights=P.volume(RHO), minlength=NX * NY)
    taken = stress_free & (overlap > 0)
    assert np.allclose(held[taken] - after[taken], overlap[taken], rtol=1e-10, atol=0.0)
    assert np.array_equal(after[~taken], held[~taken])  # stressed and tiled cells untouched
    assert np.array_equal(P.x, x) and np.array_equal(P.y, y) and np.array_equal(P.mass, mass)
    assert P.nu.max() <= nu_max and np.all(P.nu >= nu)
    for c in np.flatnonzero(taken):  # loosest first: the packed share up to a common level
        mine = cell == c
        raised = P.nu[mine] > nu[mine]
        assert raised.any() and np.allclose(P.nu[mine][raised], P.nu[mine][raised].max())
        assert np.all(nu[mine][~raised] >= P.nu[mine][raised].max() - 1e-12)
