"""The inclined-settling case on a coarse grid (0.2 mm cells, 10 columns): upright, its clear liquid
is produced at the hindered speed times the width (Ponder-Nakamura-Kuroda's limit, Kynch's top shock);
tilted by 30 degrees it produces more than upright (Boycott's effect), with the solids mass exact."""
import math

import numpy as np
import pytest

from cases import inclined_settling as inc
from cases.runner import case_module, run_case

COARSE = {"dx": 0.0002, "headspace": 0.0004, "end_time": 4.0, "outputs": 8}


def channel(tmp_path_factory, angle):
    return run_case(case_module("inclined-settling"), {**COARSE, "angle": angle},
                    out=tmp_path_factory.mktemp(f"inc{angle:g}"), progress=False, plot=False)


@pytest.fixture(scope="module")
def upright(tmp_path_factory):
    return channel(tmp_path_factory, 0.0)


@pytest.fixture(scope="module")
def tilted(tmp_path_factory):
    return channel(tmp_path_factory, 30.0)


def test_upright_the_clear_liquid_is_produced_at_the_hindered_speed_times_the_width(upright):
    st, b = upright.settings, upright.grid.length_x
    v0 = inc.hindered_speed(st)
    stokes = (2650.0 - 1000.0) * 9.81 * 20e-6 ** 2 / (18 * 1e-3)  # 20 um quartz in water
    assert v0 == pytest.approx(stokes * (1 - 0.05) ** 4.7, rel=1e-3)  # Richardson-Zaki, nu0 0.05, n 4.7
    assert np.allclose(upright.series["clear_rate_pnk"], v0 * b, rtol=1e-12)
    _, rate = inc.measured_rate(upright)
    assert rate[0] == pytest.approx(v0 * b, rel=0.01)     # before a bed has formed


def test_tilted_it_produces_more_clear_liquid_with_the_solids_mass_exact(upright, tilted):
    s, st = tilted.series, tilted.settings
    assert s["solids_mass"][-1] == pytest.approx(s["solids_mass"][0], rel=1e-13)
    assert np.max(s["max_nu"]) < st["nu_max"]
    assert int(s["unconverged_steps"][-1]) == 0
    assert s["clear_volume"][-1] > 1.2 * upright.series["clear_volume"][-1]
    # PNK's rate exceeds the upright one by the wetted downward-facing wall's horizontal width
    theta = math.radians(st["angle"])
    assert s["clear_rate_pnk"][0] > inc.hindered_speed(st) * tilted.grid.length_x * math.cos(theta) * 2
