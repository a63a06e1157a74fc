"""The packing of a part-filled cell (SolidsModel(full_cell_fill=...), solids/model.py), and the
deposit it builds.

A cell whose particles' bulk volume fills at least full_cell_fill of it has their packing; one
filled less has its mass spread over that share of the cell, so that the fringe the quadratic
B-spline spreads beyond a free surface stays below nu_min and carries no stress. The share is also
how full a cell of landing grains must be before it carries stress and stops them, so it sets how
densely a deposit packs: below 0.5 a heap freezes as a skeleton of particles standing apart
(docs/heap.md, "The deposit's fill"), and such values are refused."""
import numpy as np
import pytest

import twophase as tp
from solids.material import GranularMaterial
from cases import heap
from solids.model import MIN_FULL_CELL_FILL, SolidsModel
from twophase.errors import InputError

from heap_runs import pour

RHO = 3000.0
MAT = GranularMaterial(density=RHO, phi_deg=30, n=5, nu_min=0.4, nu_max=0.64, C=0.5 * RHO * 9.81)


def layer(full_cell_fill, depth_cells=0.7):
    """A layer depth_cells x dx deep at nu 0.5 on a no-slip floor."""
    dx = 0.05
    scene = tp.Scene(solids=MAT, domain=tp.Domain(0.5, 0.2, dx),
                     blocks=(tp.Block(0.0, 0.5, 0.0, depth_cells * dx, 0.5),),
                     boundaries=tp.Boundaries(bottom=tp.Wall("no-slip")), time=tp.TimeControl(end_time=1))
    return SolidsModel(scene, full_cell_fill=full_cell_fill)


def test_a_cell_filled_past_the_share_has_its_particles_packing_and_one_below_is_diluted():
    """The bottom row of a layer 0.7 dx deep is about 0.69 full: at 0.5 it has the layer's packing
    0.5, at 1 the packing 0.5 x fill; the row above (about 0.01 full) is diluted either way."""
    for f in (0.5, 0.75, 1.0):
        m = layer(f)
        fill, nu = m.fill[2:-2, :2], m.nu[2:-2, :2]  # away from the side walls
        full = fill >= f
        assert nu[full] == pytest.approx(np.full(full.sum(), 0.5), rel=1e-12)  # the particles' packing
        assert nu[~full] == pytest.approx(0.5 * fill[~full] / f, rel=1e-12)
        assert np.all(~full[:, 1])
    fill0 = layer(0.5).fill[2:-2, 0]
    assert np.all((fill0 > 0.6) & (fill0 < 0.75))
    assert np.all(layer(0.5).nu[2:-2, 0] == pytest.approx(0.5))
    assert np.all(layer(1.0).nu[2:-2, 0] == pytest.approx(0.5 * fill0, rel=1e-12))


def test_full_cell_fill_outside_its_range_is_refused_by_name():
    assert MIN_FULL_CELL_FILL == 0.5
    for f in (0.0, -0.1, 0.25, 0.49, 1.5):
        with pytest.raises(InputError, match=r"full_cell_fill.*\[0\.5, 1\]"):
            layer(f)


def test_the_deposit_of_a_gentle_pour_fills_the_heap_it_forms(tmp_path):
    """The particles' bulk volumes fill the area under the heap's surface (cases/heap_surface.py,
    deposit_fill), so the packing that carries the heap's stress is the packing of the space it
    occupies. Measured (phi = 20, gentle pour with loaded_edge, dx 0.025, 50 outputs): 0.910 at
    0.5; 1.072 at 0.75; at 0.25 (now refused) 0.53, a skeleton at mass fraction 0.215 below
    nu_min = 0.4 that still carried stress. A seeded block measures 1 exactly."""
    res = pour(tmp_path, 20.0, 50, **heap.GENTLE_POUR, loaded_edge=True)
    fill = res.series["deposit_fill"][-1]
    assert 0.85 <= fill <= 1.1
    block = heap.run(out=tmp_path / "block", progress=False, mode="collapse", dx=0.025, settle_time=0.05, outputs=1)
    assert block.series["deposit_fill"][0] == pytest.approx(1.0, abs=1e-12)
