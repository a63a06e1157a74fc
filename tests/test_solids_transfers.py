"""APIC particle <-> grid transfers on the MAC grid with wall folding (solids/transfers.py)."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import twophase as tp
from solids.material import GranularMaterial
from solids.model import SolidsModel
from solids.particles import seed_block
from solids.transfers import PAD, fill_ghosts, grid_to_particles, particles_to_grid

NX, NY, DX = 12, 9, 0.1
RHO = 3000.0
SETTINGS = settings(max_examples=25, deadline=None)


def scatter(x, y, u=None, v=None, cu=None, cv=None, m=None, vol=None, nx=NX, ny=NY, dx=DX):
    n = len(x)
    z = np.zeros(n)
    u = z if u is None else u
    v = z if v is None else v
    cu = np.zeros((n, 2)) if cu is None else cu
    cv = np.zeros((n, 2)) if cv is None else cv
    m = np.ones(n) if m is None else m
    vol = m / (RHO * 0.5) if vol is None else vol
    return particles_to_grid(x, y, u, v, cu, cv, m, vol, dx, nx, ny, -1.0, -1.0)


def random_particles(rng, n, lo_x=0.0, hi_x=NX * DX, lo_y=0.0, hi_y=NY * DX):
    return rng.uniform(lo_x, hi_x, n), rng.uniform(lo_y, hi_y, n)


@SETTINGS
@given(seed=st.integers(0, 2 ** 32 - 1), n=st.integers(1, 300))
def test_p2g_conserves_mass_everywhere_including_walls_and_corners(seed, n):
    rng = np.random.default_rng(seed)
    x, y = random_particles(rng, n)
    # a share of the particles hugging the walls and sitting in the corners (exactly on them too)
    k = n // 3
    x[:k] = rng.choice([0.0, 1e-9, 0.3 * DX, NX * DX - 0.2 * DX, NX * DX], k)
    y[: k // 2] = rng.choice([0.0, 0.1 * DX, NY * DX - 1e-9, NY * DX], k // 2)
    m = rng.uniform(0.1, 2.0, n)
    mu, pu, mv, pv, mc, vc = scatter(x, y, m=m)
    total = m.sum()
    assert mu.shape == (NX + 1, NY) and mv.shape == (NX, NY + 1) and mc.shape == (NX, NY)
    for a in (mu, mv, mc):
        assert abs(a.sum() - total) <= 1e-13 * total
        assert a.min() >= 0.0


@SETTINGS
@given(seed=st.integers(0, 2 ** 32 - 1), n=st.integers(1, 200))
def test_p2g_conserves_linear_momentum_away_from_walls(seed, n):
    """APIC: sum_f w_fp (x_f - x_p) = 0, so the affine part adds no momentum; without folding the
    face momenta sum to the particle momenta."""
    rng = np.random.default_rng(seed)
    x, y = random_particles(rng, n, 2 * DX, (NX - 2) * DX, 2 * DX, (NY - 2) * DX)
    u, v = rng.normal(size=n), rng.normal(size=n)
    cu, cv = rng.normal(size=(n, 2)) * 10, rng.normal(size=(n, 2)) * 10
    m = rng.uniform(0.1, 2.0, n)
    mu, pu, mv, pv, mc, vc = scatter(x, y, u, v, cu, cv, m)
    scale = (m * (np.abs(u) + np.abs(v) + DX * np.abs(cu).sum(1) + DX * np.abs(cv).sum(1))).sum()
    assert abs(pu.sum() - (m * u).sum()) <= 1e-13 * scale
    assert abs(pv.sum() - (m * v).sum()) <= 1e-13 * scale


@SETTINGS
@given(seed=st.integers(0, 2 ** 32 - 1), a=st.tuples(*[st.floats(-2, 2)] * 6))
def test_apic_round_trip_reproduces_an_affine_field(seed, a):
    """u = a0 + a1 x + a2 y, v = a3 + a4 x + a5 y carried with its exact gradient: P2G gives the
    field's values on every face, G2P returns the particle velocities and gradients exactly."""
    rng = np.random.default_rng(seed)
    n = 400
    x, y = random_particles(rng, n, 2 * DX, (NX - 2) * DX, 2 * DX, (NY - 2) * DX)
    u = a[0] + a[1] * x + a[2] * y
    v = a[3] + a[4] * x + a[5] * y
    cu = np.tile([a[1], a[2]], (n, 1))
    cv = np.tile([a[4], a[5]], (n, 1))
    m = rng.uniform(0.1, 2.0, n)
    mu, pu, mv, pv, mc, vc = scatter(x, y, u, v, cu, cv, m)
    ug = np.divide(pu, mu, out=np.zeros_like(pu), where=mu > 0)
    vg = np.divide(pv, mv, out=np.zeros_like(pv), where=mv > 0)
    xf, yc = np.meshgrid(np.arange(NX + 1) * DX, (np.arange(NY) + 0.5) * DX, indexing="ij")
    xc, yf = np.meshgrid((np.arange(NX) + 0.5) * DX, np.arange(NY + 1) * DX, indexing="ij")
    scale = 1.0 + sum(abs(c) for c in a)
    assert np.allclose(ug[mu > 0], (a[0] + a[1] * xf + a[2] * yc)[mu > 0], rtol=0, atol=1e-12 * scale)
    assert np.allclose(vg[mv > 0], (a[3] + a[4] * xc + a[5] * yf)[mv > 0], rtol=0, atol=1e-12 * scale)
    # gather at particles whose stencils see only faces that carry mass (all of them do: their own)
    rule = ((1.0, 0.0), (1.0, 0.0))
    u_pad = fill_ghosts(ug, False, True, rule, rule)
    v_pad = fill_ghosts(vg, True, False, rule, rule)
    up, vp = np.zeros(n), np.zeros(n)
    cup, cvp = np.zeros((n, 2)), np.zeros((n, 2))
    grid_to_particles(x, y, u_pad, v_pad, DX, up, vp, cup, cvp)
    assert np.allclose(up, u, rtol=0, atol=1e-11 * scale)
    assert np.allclose(vp, v, rtol=0, atol=1e-11 * scale)
    assert np.allclose(cup, cu, rtol=0, atol=1e-10 * scale)
    assert np.allclose(cvp, cv, rtol=0, atol=1e-10 * scale)


@pytest.mark.parametrize("per_side", [1, 2, 3])
def test_cell_fraction_of_a_seeded_block_is_its_nu_in_the_interior_and_at_walls(per_side):
    """A block filling the lower left of the box from the floor and the left wall (and one spanning
    the full width, touching both side walls): every cell not on the block's free edges has the
    block's nu, including the cells next to the floor, the walls and in the corners (folding)."""
    nu0 = 0.53
    mat = GranularMaterial(density=RHO, phi_deg=30, n=5, nu_min=0.4, nu_max=0.64, C=1e4)
    for block, full_x in ((tp.Block(0.0, 0.6, 0.0, 0.5, nu0), 6), (tp.Block(0.0, NX * DX, 0.0, 0.4, nu0), NX)):
        sc = tp.Scene(solids=mat, domain=tp.Domain(NX * DX, NY * DX, DX), blocks=(block,),
                      particles_per_cell=per_side)
        m = SolidsModel(sc)
        ny_full = int(round(block.y1 / DX))
        inner = m.nu[: full_x - (1 if full_x < NX else 0), : ny_full - 1]
        assert inner.size > 0
        assert np.allclose(inner, nu0, rtol=1e-12, atol=0), inner
        # the same directly from the kernel
        P = seed_block(block, DX, per_side, RHO)
        mu, pu, mv, pv, mc, vc = particles_to_grid(P.x, P.y, P.u, P.v, P.cu, P.cv, P.mass, P.volume(RHO),
                                                   DX, NX, NY, -1.0, -1.0)
        nu = mc / RHO / np.maximum(vc, DX * DX)
        assert np.allclose(nu[: full_x - (1 if full_x < NX else 0), : ny_full - 1], nu0, rtol=1e-12, atol=0)
        assert abs(mc.sum() - P.mass.sum()) <= 1e-13 * P.mass.sum()


def test_fold_reverses_normal_momentum_at_walls():
    """A particle next to the left wall moving into it: the folded u-momentum is the direct weight
    minus the mirrored weight, so a wall-normal velocity is partly cancelled; mass is all kept."""
    x, y = np.array([0.2 * DX]), np.array([4.5 * DX])
    mu, pu, mv, pv, mc, vc = scatter(x, y, u=np.array([-1.0]), m=np.array([1.0]))
    assert mu.sum() == pytest.approx(1.0, rel=1e-14)
    assert pu.sum() < -0.0 and pu.sum() > -1.0
    assert pv.sum() == 0.0


def test_fill_ghosts_rules():
    a = np.arange(12.0).reshape(4, 3)   # a u-like array: 4 faces in x (face-like), 3 cells in y
    out = fill_ghosts(a, False, True, ((-1.0, 2.0), (1.0, 0.0)), ((1.0, 0.0), (-1.0, 5.0)))
    i0, j0 = PAD, PAD
    # left: antisymmetric about 2 across face 0: ghost(-k) = -a(k) + 2*2
    assert out[i0 - 1, j0 + 1] == -a[1, 1] + 4.0
    # right: symmetric across face 3: ghost(4) = a(2)
    assert out[i0 + 4, j0 + 1] == a[2, 1]
    # bottom (cell-like): symmetric: ghost(-1) = a(0)
    assert out[i0 + 1, j0 - 1] == a[1, 0]
    # top: antisymmetric about 5: ghost(3) = -a(2) + 10
    assert out[i0 + 1, j0 + 3] == -a[1, 2] + 10.0
