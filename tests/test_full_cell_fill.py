"""The packing of a part-filled cell (SolidsModel(full_cell_fill=...), solids/model.py).

A cell whose particles' bulk volume fills at least full_cell_fill of it has their packing; one
filled less has its mass spread over that share of the cell, so that the fringe the quadratic
B-spline spreads beyond a free surface stays below nu_min and carries no stress. The default 0.5
also dilutes the thin, part-filled toe of a pour: its cells then sit just above nu_min, where
p_c(nu) is a few tens of Pa, and the toe spreads over the floor long after the heap above it has
stopped (the fastest particles 1 s after the feed: stressed, at nu_p 0.400-0.402, in the bottom row,
tests/validation/heap.md). With 2 x 2 particles per cell, 0.25 is one particle's bulk."""
import numpy as np
import pytest

import twophase as tp
from cases import heap
from solids.model import SolidsModel
from twophase.errors import InputError

from heap_runs import pour

RHO = 3000.0
MAT = tp.GranularMaterial(density=RHO, phi_deg=30, n=5, nu_min=0.4, nu_max=0.64, C=0.5 * RHO * 9.81)


def layer(full_cell_fill):
    """A layer 0.35 dx deep at nu 0.5 on a no-slip floor: its cells are about a third full."""
    dx = 0.05
    scene = tp.Scene(solids=MAT, domain=tp.Domain(0.5, 0.2, dx), blocks=(tp.Block(0.0, 0.5, 0.0, 0.35 * dx, 0.5),),
                     boundaries=tp.Boundaries(bottom=tp.Wall("no-slip")), time=tp.TimeControl(end_time=1))
    return SolidsModel(scene, full_cell_fill=full_cell_fill)


def test_a_cell_filled_past_the_share_has_its_particles_packing_and_one_below_is_diluted():
    """The bottom row is 0.345 full: at 0.25 it has the layer's packing 0.5, at 0.5 the packing
    0.5 x 0.345 / 0.5; the row above (0.005 full) is diluted either way."""
    for f in (0.25, 0.5):
        m = layer(f)
        fill, nu = m.fill[2:-2, :2], m.nu[2:-2, :2]  # away from the side walls
        full = fill >= f
        assert nu[full] == pytest.approx(np.full(full.sum(), 0.5), rel=1e-12)  # the particles' packing
        assert nu[~full] == pytest.approx(0.5 * fill[~full] / f, rel=1e-12)
        assert np.all(fill[:, 0] == pytest.approx(0.345, abs=1e-3)) and np.all(~full[:, 1])
    assert np.all(layer(0.25).nu[2:-2, 0] == pytest.approx(0.5))
    assert np.all(layer(0.5).nu[2:-2, 0] == pytest.approx(0.345, abs=1e-3))


def test_full_cell_fill_outside_0_1_is_refused_by_name():
    for f in (0.0, -0.1, 1.5):
        with pytest.raises(InputError, match="full_cell_fill"):
            layer(f)


def test_the_toe_of_gentle_phi_20_pours_stops_only_when_part_filled_cells_keep_their_packing(tmp_path):
    """Two gentle pours at phi = 20 with loaded_edge, dx 0.025 (outputs 50 and 80). Measured: with
    full_cell_fill 0.25 19.6 / 20.2 deg, at rest (3.1e-8 and 7.4e-7 m/s at the end); with 0.5
    17.4 / 15.8 deg, still moving at 2.3e-2 / 4.8e-2 m/s 1 s after the feed stopped, the toe's
    stressed particles at nu_p 0.401 spreading over the floor."""
    def gentle(f, k):
        return pour(tmp_path / f"{f}-{k}", 20.0, k, **heap.GENTLE_POUR, loaded_edge=True, full_cell_fill=f)
    for k in (50, 80):
        quarter, half = gentle(0.25, k), gentle(0.5, k)
        assert heap.at_rest_within(quarter) and abs(quarter.series["slope_angle"][-1] - 20.0) <= 3.0
        assert not heap.at_rest_within(half) and half.series["max_speed"][-1] > 1e-2
