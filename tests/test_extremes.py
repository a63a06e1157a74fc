"""The solids cases at the edges of their settings: each run either goes to its end with a finite
state, a packing 0 <= nu < nu_max and its mass conserved, or is refused before it starts with a
message naming the setting and its valid range. The ranges a case's --help states are the ones
tested here (coarse grids, short runs)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from cases import bin_flow, heap, inclined_settling, passive_earth_pressure, tailings_settling
from cases.settings import resolve
from cases.runner import run_case
from twophase.errors import InputError

NU_MAX = 0.64
RUNS = {  # coarse, short runs of each solids case
    "passive": (passive_earth_pressure, {"dx": 0.1, "outputs": 4, "end_displacement": 0.02}),
    "bin": (bin_flow, {"dx": 0.025, "bin_width": 0.3, "aperture": 0.1, "fill_height": 0.3, "end_time": 0.05,
                       "outputs": 1}),
    "heap": (heap, {"dx": 0.04, "feed_time": 0.4, "settle_time": 0.2, "outputs": 2}),
    "collapse": (heap, {"mode": "collapse", "dx": 0.04, "settle_time": 0.2, "outputs": 2}),
}
SETTLING = (tailings_settling, {"dx": 0.002, "width": 0.006, "headspace": 0.004, "outputs": 2})


def never_tensile_n(phi_deg):
    """n = sqrt(3) / (2 sin phi), Srivastava & Sundaresan's recommendation."""
    return math.sqrt(3.0) / (2.0 * math.sin(math.radians(phi_deg)))


def run(tmp_path, case, **settings):
    module, base = RUNS[case]
    return run_case(module, {**base, **settings}, out=tmp_path, progress=False, plot=False)


def assert_sound(res, case):
    """Finished; every series finite; 0 <= nu < nu_max; mass conserved to round-off."""
    s = res.series
    assert res.status == "finished", res.attrs.get("message")
    for name, values in s.items():
        assert np.all(np.isfinite(values)), name
    assert 0.0 <= np.min(s["max_nu"]) and np.max(s["max_nu"]) < NU_MAX
    mass = s["solids_mass"]
    if case == "bin":
        assert np.max(np.abs(s["mass_balance_error"])) < 1e-12
    elif case == "heap":
        assert np.max(np.abs(s["mass_balance"])) <= 1e-12 * max(np.max(s["fed_mass"]), 1.0)
    else:
        assert np.ptp(mass) <= 1e-12 * mass[0]


@pytest.mark.parametrize("phi", [1.0, 10.0, 45.0, 60.0, 89.0])
@pytest.mark.parametrize("n_of", ["1.03", "never-tensile", "20", "50"])
def test_friction_angle_and_exponent_at_their_edges(tmp_path, phi, n_of):
    n = {"1.03": 1.03, "never-tensile": never_tensile_n(phi), "20": 20.0, "50": 50.0}[n_of]
    if n <= 1.0:  # sqrt(3)/(2 sin phi) <= 1 from phi = 60 deg on
        with pytest.raises(InputError, match=r"n = .* is out of range: valid 1 < n <= 50"):
            run(tmp_path, "passive", phi=phi, n=n)
        return
    assert_sound(run(tmp_path, "passive", phi=phi, n=n), "passive")


@pytest.mark.parametrize("case", ["bin", "heap"])
@pytest.mark.parametrize("phi, n", [(1.0, 1.03), (1.0, 50.0), (89.0, 1.03), (89.0, 50.0)])
def test_the_other_cases_at_the_friction_angle_edges(tmp_path, case, phi, n):
    assert_sound(run(tmp_path, case, phi=phi, n=n, model="srivastava-sundaresan"), case)


# The softest c' each case runs (its valid range starts there). Softer, the bin's floor beside the
# opening and the passive wall's foot pack a cell's own particles to nu_max while the cell's packing,
# which sets p_c, stays lower, and the compaction step limit stalls the run (docs/solids.md); the
# heap, which caps a particle's packing at its cell's, runs down to 1e-3.
SOFTEST = {"passive": 0.1, "bin": 0.3, "heap": 1e-3, "collapse": 1e-3}


@pytest.mark.parametrize("case", sorted(RUNS))
@pytest.mark.parametrize("edge", ["softest", "stiffest"])
def test_stiffness_at_its_edges(tmp_path, case, edge):
    assert_sound(run(tmp_path, case, c_prime=SOFTEST[case] if edge == "softest" else 5.0), case)


@pytest.mark.parametrize("case", ["passive", "bin", "heap"])
@pytest.mark.parametrize("edge", ["below", "above"])
def test_stiffness_outside_the_tested_range_is_refused(tmp_path, case, edge):
    c_prime = 0.5 * SOFTEST[case] if edge == "below" else 6.0
    with pytest.raises(InputError, match=rf"c_prime = .* is out of range: valid {SOFTEST[case]:g} <= c_prime <= 5"):
        run(tmp_path, case, c_prime=c_prime)


@pytest.mark.parametrize("case", ["passive", "bin", "collapse"])
@pytest.mark.parametrize("nu0", [0.05, 0.4, 0.401, NU_MAX - 1e-3])
def test_initial_packing_at_its_edges(tmp_path, case, nu0):
    """From a loose block that falls (0.05) through nu_min, where the material carries no stress,
    to just below nu_max."""
    assert_sound(run(tmp_path, case, nu0=nu0), case)


@pytest.mark.parametrize("case", ["passive", "bin", "collapse"])
def test_an_initial_packing_at_nu_max_is_refused(tmp_path, case):
    with pytest.raises(InputError, match=r"nu0 = 0.64 is out of range: valid 0 < nu0 < nu_max = 0.64"):
        run(tmp_path, case, nu0=NU_MAX)


@pytest.mark.parametrize("speed, displacement", [(1e-6, 4e-5), (10.0, 0.02)])
def test_wall_speed_at_its_edges(tmp_path, speed, displacement):
    assert_sound(run(tmp_path, "passive", wall_speed=speed, end_displacement=displacement), "passive")


@pytest.mark.parametrize("speed", [5e-7, 11.0])
def test_wall_speed_outside_the_tested_range_is_refused(tmp_path, speed):
    with pytest.raises(InputError, match=r"wall_speed = .* is out of range: valid 1e-06 <= wall_speed <= 10"):
        run(tmp_path, "passive", wall_speed=speed)


def test_a_time_step_ten_times_the_stable_one_is_held_to_it(tmp_path):
    """dt is the largest step: set ten times above the CFL step, the run takes the CFL steps and
    gives the CFL run's result exactly; the recorded steps show it."""
    one_output = {"outputs": 1, "end_displacement": 0.1}  # steps not shortened by output times
    cfl = run(tmp_path / "cfl", "passive", **one_output)
    largest = float(np.max(cfl.series["dt"]))
    capped = run(tmp_path / "capped", "passive", dt=10 * largest, **one_output)
    assert_sound(capped, "passive")
    assert np.max(capped.series["dt"]) == largest
    for name in ("Kp", "solids_mass", "max_nu"):
        assert np.array_equal(capped.series[name], cfl.series[name]), name


@pytest.mark.parametrize("settings", [
    {"density": 1010.0, "end_time": 2000.0},  # density ratio 1.01
    {"density": 8000.0, "end_time": 200.0},  # density ratio 8
    {"diameter": 2e-3, "end_time": 0.05},  # 2 mm grains, Stokes-hindered drag
    {"diameter": 2e-3, "drag": "wen-yu", "end_time": 0.2},
    {"nu0": 1e-4, "end_time": 200.0},
    {"nu0": NU_MAX - 1e-3, "end_time": 200.0},
], ids=["density-ratio-1.01", "density-ratio-8", "d-2mm", "d-2mm-wen-yu", "nu0-1e-4", "nu0-nu_max-1e-3"])
def test_the_coupled_column_at_its_edges(tmp_path, settings):
    """The coupled case at the issue's extremes it runs (d = 5 um is open: docs/settling.md)."""
    module, base = SETTLING
    res = run_case(module, {**base, **settings}, out=tmp_path, progress=False, plot=False)
    assert_sound(res, "settling")


@pytest.mark.parametrize("angle", [0.0, 89.9])
def test_the_tilted_channel_at_its_edges(tmp_path, angle):
    """inclined-settling upright and all but lying flat (its range is 0 <= angle < 90 deg)."""
    res = run_case(inclined_settling, {"dx": 0.0002, "headspace": 0.0006, "end_time": 2.0, "outputs": 2,
                                       "angle": angle}, out=tmp_path, progress=False, plot=False)
    assert_sound(res, "settling")


def test_a_channel_tilted_to_the_horizontal_is_refused():
    with pytest.raises(InputError, match="angle"):
        resolve(inclined_settling.SETTINGS, {"angle": 90.0})
