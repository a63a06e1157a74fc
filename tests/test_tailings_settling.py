"""The tailings-settling case on a coarse grid (2 mm cells, 3 columns): the suspension settles
onto a bed that carries stress, the solids mass is exact, nu stays below nu_max, and the run's
setting that the method cannot take (a suspension touching the lid) is refused by name."""
import numpy as np
import pytest

from cases import tailings_settling as ts
from cases.runner import case_module, run_case
from cases.settings import resolve
from twophase.errors import InputError

COARSE = {"dx": 0.002, "width": 0.006, "headspace": 0.004, "end_time": 600.0, "outputs": 6}


@pytest.fixture(scope="module")
def column(tmp_path_factory):
    return run_case(case_module("tailings-settling"), COARSE, out=tmp_path_factory.mktemp("ts"), progress=False,
                    plot=False)


def test_the_suspension_settles_into_a_bed_with_the_solids_mass_exact(column):
    s, st = column.series, column.settings
    assert s["solids_mass"][-1] == pytest.approx(s["solids_mass"][0], rel=1e-13)
    assert np.max(s["max_nu"]) < st["nu_max"]
    H0 = column.grid.length_y - st["headspace"]
    # every grain is in the bed at the end: its top is the interface, below nu0 H0 / nu_min
    assert s["interface_height"][-1] == pytest.approx(s["bed_height"][-1], abs=column.grid.dx)
    assert s["bed_height"][-1] <= st["nu0"] * H0 / st["nu_min"] + column.grid.dx
    assert s["max_solids_speed"][-1] < 0.02 * s["interface_speed_kynch"][-1]


def test_the_floor_of_the_bed_is_packed_as_its_load_requires(column):
    """At the floor k_u p_c(nu) carries the buoyant weight of every grain above (the static bed)."""
    st, dx = column.settings, column.grid.dx
    mf = np.asarray(column.field("mass_fraction").data).mean(axis=0)
    nu = np.asarray(column.field("nu").data).mean(axis=0)
    static, _ = ts.static_profile(st, mf, dx)
    assert nu[0] == pytest.approx(static[0], rel=0.01)


def test_a_suspension_touching_the_lid_is_refused():
    with pytest.raises(InputError, match="headspace"):
        ts.build(resolve(ts.SETTINGS, {**COARSE, "headspace": 0.002}))
