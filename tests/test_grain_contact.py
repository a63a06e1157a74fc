"""Two opt-in rules for grains at the edge of the material (docs/heap.md, "Light faces").

rest_on_no_slip (solids/walls.py): a grain closer to a no-slip wall than half its lattice spacing
does not move into the wall, and drops the affine gradient of that component. grid_to_loaded_particles
(solids/transfers.py): a particle of a stress-carrying cell takes its velocity from the faces of
stress-carrying cells only. Both exist because a light face over a stress-free cell falls by g dt
every step, and the grains beside it moved with it."""
import numpy as np
import pytest

import twophase as tp
from solids.material import GranularMaterial
from cases import heap
from cases import heap_measures
from solids.model import SolidsModel
from solids.particles import Particles
from solids.transfers import fill_ghosts, grid_to_loaded_particles, grid_to_particles, loaded_face_masks
from solids.walls import SIDES, rest_on_no_slip

from heap_runs import pour

RHO = 3000.0
MAT = GranularMaterial(density=RHO, phi_deg=30, n=5, nu_min=0.4, nu_max=0.64, C=0.5 * RHO * 9.81)


def _particles(x, y, v, cv):
    n = len(x)
    return Particles(np.array(x, float), np.array(y, float), np.zeros(n), np.array(v, float), np.zeros((n, 2)),
                     np.array(cv, float), np.full(n, 1.0), np.full(n, 0.42))


def test_a_grain_touching_a_no_slip_wall_does_not_move_into_it_and_others_keep_their_motion():
    grid = tp.Domain(0.4, 0.2, 0.02).grid()
    reach = 0.005
    # touching and falling; touching and rising; above the reach and falling; touching the (free-slip) top
    P = _particles([0.1, 0.2, 0.3, 0.1], [0.004, 0.003, 0.006, 0.197], [-0.2, 0.3, -0.2, 0.4],
                   [[1.0, -20.0], [1.0, -20.0], [1.0, -20.0], [1.0, 5.0]])
    signs = {"left": 1.0, "right": 1.0, "bottom": -1.0, "top": 1.0}
    still = {s: (0.0, 0.0) for s in SIDES}
    rest_on_no_slip(P.x, P.y, P.u, P.v, P.cu, P.cv, grid, {s: 0.0 for s in SIDES}, signs, still, reach)
    assert P.v.tolist() == [0.0, 0.3, -0.2, 0.4]
    assert P.cv[0].tolist() == [0.0, 0.0] and P.cv[1].tolist() == [0.0, 0.0]  # PIC for the touching grains
    assert P.cv[2].tolist() == [1.0, -20.0] and P.cv[3].tolist() == [1.0, 5.0]
    # a floor rising at 0.1 m/s carries the grain touching it
    P = _particles([0.1], [0.004], [-0.2], [[0.0, 0.0]])
    rising = dict(still, bottom=(0.1, 0.0))
    rest_on_no_slip(P.x, P.y, P.u, P.v, P.cu, P.cv, grid, {s: 0.0 for s in SIDES}, signs, rising, reach)
    assert P.v[0] == pytest.approx(0.1)


def _grains_on_the_floor(rest):
    """One row of stress-free grains (two per cell, at nu_p 0.42, filling about 0.4 of their cells) at
    0.6 of half their spacing above a no-slip floor, a second row above them; 20 steps."""
    dx = 0.05
    x = np.arange(0.0125, 0.5, 0.025)
    xs = np.concatenate([x, x])
    ys = np.concatenate([np.full(x.size, 0.6 * 0.0125), np.full(x.size, 0.02)])
    n = xs.size
    P = Particles(xs, ys, np.zeros(n), np.zeros(n), np.zeros((n, 2)), np.zeros((n, 2)),
                  np.full(n, RHO * 0.42 * 0.025 ** 2 * 0.4), np.full(n, 0.42))
    scene = tp.Scene(solids=MAT, domain=tp.Domain(0.5, 0.2, dx), boundaries=tp.Boundaries(bottom=tp.Wall("no-slip")),
                     time=tp.TimeControl(end_time=1))
    m = SolidsModel(scene, particles=P, rest_on_no_slip=rest)
    y0 = m.particles.y[:x.size].copy()
    for _ in range(20):
        m.advance(0.005)
    assert not m.solver.active[:m.op.n_cells].any()  # the grains carry no stress
    return y0, m.particles.y[:x.size], m.particles.v[:x.size]


def test_grains_resting_on_the_floor_stay_there_with_the_rule_and_are_pressed_into_it_without():
    y0, y, v = _grains_on_the_floor(rest=True)
    assert np.all(y >= y0 - 1e-15) and np.all(v >= 0.0)
    y0, y, v = _grains_on_the_floor(rest=False)
    assert np.all(y < y0 - 1e-5) and np.all(v < 0.0)  # the face above them falls by g dt every step


def test_a_particle_of_a_loaded_cell_moves_with_the_loaded_faces_only():
    """A 4 x 3 grid: cells of column 0 carry stress and are at rest; column 1 carries none and its
    v faces fall at 0.2 m/s. A particle of a loaded cell near column 1 reads that fall through the
    B-spline; with the rule it does not, and its gradient is dropped. A particle whose stencil lies
    on loaded faces only keeps grid_to_particles' values."""
    nx, ny, dx = 4, 3, 0.1
    active = np.zeros((nx, ny), bool)
    active[0, :] = True
    active[2:, :] = True
    u = np.zeros((nx + 1, ny))
    v = np.zeros((nx, ny + 1))
    v[1, 1:] = -0.2
    mirror = ((1.0, 0.0), (1.0, 0.0))
    u_pad = fill_ghosts(u, False, True, mirror, mirror)
    v_pad = fill_ghosts(v, True, False, mirror, mirror)
    xp, yp = np.array([0.09, 0.35]), np.array([0.15, 0.15])
    up, vp, cu, cv = np.zeros(2), np.zeros(2), np.zeros((2, 2)), np.zeros((2, 2))
    grid_to_particles(xp, yp, u_pad, v_pad, dx, up, vp, cu, cv)
    assert vp[0] < -0.05  # the particle of the loaded cell (0, 1) moves with the stress-free column
    before = (up.copy(), vp.copy(), cu.copy(), cv.copy())
    grid_to_loaded_particles(xp, yp, np.array([True, True]), u_pad, v_pad, *loaded_face_masks(active), dx,
                             up, vp, cu, cv)
    assert vp[0] == pytest.approx(0.0, abs=1e-15) and cv[0].tolist() == [0.0, 0.0]
    assert vp[1] == before[1][1] and cv[1].tolist() == before[3][1].tolist()  # stencil wholly loaded


def test_with_loaded_transfer_a_gentle_phi_30_pour_stands_at_phi_and_rests_where_it_crept_without(tmp_path):
    """The gentle pour with loaded_edge at dx 0.0125, 70 outputs (docs/heap.md, "Light
    faces"): without loaded_transfer its heap still moved at 8.6e-3 m/s 1 s after the feed (27.1 deg);
    with it the heap stands at 28.9 deg and is at rest (4e-8 m/s) 0.75 s after the feed. Over nine
    pours per phi the rule brought phi = 20 and 30 to rest in the band in 9 of 9 each."""
    common = dict(heap.GENTLE_POUR, dx=0.0125, loaded_edge=True)
    with_rule = pour(tmp_path / "with", 30.0, 70, loaded_transfer=True, **common)
    assert heap_measures.at_rest_within(with_rule)
    assert abs(with_rule.series["slope_angle"][-1] - 30.0) <= 3.0
    without = pour(tmp_path / "without", 30.0, 70, **common)
    assert without.series["max_speed"][-1] > 1e-3
