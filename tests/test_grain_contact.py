"""An opt-in rule for grains at the edge of the material (docs/heap.md, "Light faces").

grid_to_loaded_particles (solids/transfers.py): a particle of a stress-carrying cell takes its
velocity from the faces of stress-carrying cells only. It exists because a light face over a
stress-free cell falls by g dt every step, and the grains beside it moved with it."""
import numpy as np
import pytest

from cases import heap
from cases import heap_measures
from solids.transfers import fill_ghosts, grid_to_loaded_particles, grid_to_particles, loaded_face_masks

from heap_runs import pour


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
