"""Bin discharge through a floor aperture (solids/outflow.py, cases/bin_flow.py) on a coarse grid.

The flowing runs use n = sqrt(3)/(2 sin phi), the never-tensile exponent: with n = 5 the yield set
admits in-plane uniaxial compression (an unconfined strength of about 0.23 p_c at phi = 20 deg), and
the rigid-plastic solve finds the arch over the slot that this allows (measured: the n = 5 bin stays
at rest).
Numba threads are set to one here: on the shared 2-core machine the parallel projection loop of the
small grids is several times slower with threads than without.
"""
import math

import numba
import numpy as np
import pytest

from cases import bin_flow as bf
from cases.runner import run_case
from cases.settings import resolve
from solids.outflow import Outflow
from solids.particles import Particles
from solids.transfers import particles_to_grid
from twophase.errors import InputError
from twophase.scene import Boundaries, Domain, Wall

N_NT = math.sqrt(3) / (2 * math.sin(math.radians(20.0)))  # never-tensile n at phi = 20 deg
SMALL = {"dx": 0.025, "bin_width": 0.3, "aperture": 0.1, "fill_height": 0.3, "model": "srivastava-sundaresan", "n": N_NT}


@pytest.fixture(scope="module", autouse=True)
def one_thread():
    prev = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(prev)


@pytest.fixture(scope="module")
def flowing(tmp_path_factory):
    out = tmp_path_factory.mktemp("bin")
    return run_case(bf, {**SMALL, "end_time": 0.8, "outputs": 16}, out=out, progress=False, plot=True)


def _particles(x, y, m=1.0):
    x, y = np.asarray(x, float), np.asarray(y, float)
    z = np.zeros_like(x)
    return Particles(x, y, z.copy(), z.copy(), np.zeros((len(x), 2)), np.zeros((len(x), 2)), np.full(len(x), m),
                     np.full(len(x), 0.5))


def _outflow(gaps=((0.2, 0.3),)):
    dom = Domain(0.5, 0.5, 0.05)
    return Outflow(dom.grid(), Boundaries(bottom=Wall("friction", friction_deg=20, apertures=gaps))), dom


def test_particles_leave_only_where_their_path_crosses_the_aperture():
    of, _ = _outflow()
    # old positions above the floor, new ones below it; crossing points x = 0.25, 0.15, 0.35 and
    # 0.25 (a slanted path that ends outside the slot but crosses inside it), and 0.083 (a path
    # ending inside the slot's x-range but crossing the floor to its left)
    x_old = np.array([0.25, 0.15, 0.35, 0.20, 0.05])
    y_old = np.array([0.01, 0.01, 0.01, 0.01, 0.01])
    P = _particles([0.25, 0.15, 0.35, 0.40, 0.25], [-0.01, -0.01, -0.01, -0.03, -0.05], m=2.0)
    stay = of.remove(P, x_old, y_old)
    assert stay.tolist() == [False, True, True, False, True]
    assert of.discharged_mass == 4.0
    # a particle still inside is never removed, even right above the slot
    assert of.remove(_particles([0.25], [1e-6]), np.array([0.25]), np.array([0.01])).all()


def test_no_fold_beyond_an_aperture():
    """A particle just above the slot loses the B-spline weight that lies below the floor (no mirror);
    the same particle above the closed floor keeps all of it (folded)."""
    of, dom = _outflow()
    g = dom.grid()
    for x, open_ in ((0.25, True), (0.075, False)):
        P = _particles([x], [0.01], m=1.0)
        P.v[:] = -1.0
        mu, pu, mv, pv, mc, vc = particles_to_grid(P.x, P.y, P.u, P.v, P.cu, P.cv, P.mass, P.volume(3000.0),
                                                   g.dx, g.nx, g.ny, -1.0, -1.0, of.fold_masks)
        if open_:
            assert mc.sum() < 0.9 and mu.sum() < 0.9 and mv.sum() < 0.99
            assert np.all(pv <= 0.0)  # nothing reflected upwards
        else:
            assert mc.sum() == pytest.approx(1.0, rel=1e-12) and mv.sum() == pytest.approx(1.0, rel=1e-12)


def test_aperture_input_is_checked():
    with pytest.raises(InputError, match="out of range"):
        _outflow(((0.4, 0.6),))
    with pytest.raises(InputError, match="at least one cell"):
        _outflow(((0.23, 0.27),))  # no cell centre (0.225, 0.275) inside
    with pytest.raises(InputError, match="no-slip"):
        Outflow(Domain(0.5, 0.5, 0.05).grid(), Boundaries(bottom=Wall("no-slip", apertures=((0.2, 0.3),))))
    with pytest.raises(InputError, match="aperture"):
        bf.build(resolve(bf.SETTINGS, {"aperture": 0.6}))


def test_mass_inside_plus_discharged_is_the_initial_mass(flowing):
    s = flowing.series
    assert np.all(np.abs(s["mass_balance_error"]) <= 1e-13)
    M0 = s["solids_mass"][0]
    np.testing.assert_allclose(s["solids_mass"] + s["discharged_mass"], M0, rtol=1e-13)
    assert s["discharged_mass"][-1] > 0.5 * M0  # it does discharge
    assert np.all(np.diff(s["particles"]) <= 0) and s["particles"][-1] < s["particles"][0]


def test_discharge_rate_is_steady_and_of_beverloo_size(flowing):
    """Between 20 % and 50 % discharged (what this short run reaches) the rate over each tenth of
    the mass stays within 15 % of the mean (the issue's 10 % is for a bin 5 apertures wide; this
    one is 3, with 3 cells of fill above the slot at the end), and W / (rho_b g^1/2 D^3/2) is of
    order one (2-D Beverloo)."""
    mean, dev = bf.steady_rate(flowing, hi=0.5)
    assert dev < 0.15
    st = flowing.settings
    rho_b = st["density"] * st["nu0"]
    c_b = mean / (rho_b * math.sqrt(9.81) * st["aperture"] ** 1.5)
    assert 0.5 < c_b < 2.0


def test_bottom_corners_are_stagnant(flowing):
    """While 20-50 % is discharged every particle in the bottom corner boxes ((W - D)/8 a side)
    moves at under 2 % of the mean aperture speed: dead zones (report section 4, Fig. 9)."""
    s = flowing.series
    share = s["discharged_mass"] / s["solids_mass"][0]
    m = (share > 0.2) & (share < 0.5)
    assert m.sum() >= 2
    assert np.all(s["corner_speed_ratio"][m] < 0.02)
    assert np.all(s["aperture_velocity"][m] > 0.5)  # while the core flows at ~1 m/s


def test_figures_written(flowing):
    assert {p.name for p in flowing.figures} == {"nu.png", "velocity.png", "aperture_velocity.png", "discharge.png"}


def test_closed_bin_discharges_nothing_and_stays_at_rest(tmp_path):
    r = run_case(bf, {**SMALL, "aperture": 0.0, "end_time": 0.2, "outputs": 2}, out=tmp_path, progress=False,
                 plot=False)
    s = r.series
    assert np.all(s["discharged_mass"] == 0.0) and np.all(s["particles"] == s["particles"][0])
    assert s["max_speed"][-1] < 1e-5
    assert s["solids_mass"][-1] == s["solids_mass"][0]


def test_restart_while_discharging_is_bit_for_bit():
    s = resolve(bf.SETTINGS, SMALL)
    _, a = bf.build(s)
    crossings = []
    remove = a.outflow.remove

    def spy(P, x_old, y_old):
        stay = remove(P, x_old, y_old)
        k = ~stay
        f = y_old[k] / (y_old[k] - P.y[k])
        crossings.extend(x_old[k] + f * (P.x[k] - x_old[k]))
        return stay

    a.outflow.remove = spy
    for _ in range(6):
        a.advance(a.stable_dt())
    assert a.outflow.discharged_mass > 0 and a.particles.count < a.particle_divergence.size + 1
    state = {k: np.array(v, copy=True) for k, v in a.get_state().items()}
    for _ in range(3):
        a.advance(a.stable_dt())
    _, b = bf.build(s)
    b.set_state(state)
    for _ in range(3):
        b.advance(b.stable_dt())
    assert a.time == b.time and a.outflow.discharged_mass == b.outflow.discharged_mass
    for k, v in a.get_state().items():
        assert np.array_equal(v, b.get_state()[k]), k
    # every particle that left crossed the floor inside the slot [0.1, 0.2] m
    assert len(crossings) > 0 and 0.1 <= min(crossings) and max(crossings) <= 0.2
    assert a.particle_divergence.shape == a.particle_stressed.shape == (a.particles.count,)


def test_an_open_floor_lets_everything_out_and_the_run_goes_on():
    """A floor of kind outflow is open over its whole width: the block falls out, the mass balance
    holds with nothing left inside, and stepping an empty domain is harmless."""
    import twophase as tp
    from solids.material import GranularMaterial
    from solids.model import SolidsModel
    mat = GranularMaterial(density=3000, phi_deg=20, n=N_NT, C=0.5 * 3000 * 9.81)
    scene = tp.Scene(name="open", solids=mat, domain=tp.Domain(0.2, 0.2, 0.05),
                     boundaries=tp.Boundaries(bottom=Wall("outflow")), blocks=(tp.Block(0, 0.2, 0, 0.1, 0.53),))
    m = SolidsModel(scene)
    M0 = m.initial_mass
    for _ in range(200):
        m.advance(m.stable_dt())
        if not m.particles.count:
            break
    assert m.particles.count == 0 and m.outflow.discharged_mass == pytest.approx(M0, rel=1e-14)
    m.advance(m.stable_dt())
    assert m.diagnostics()["solids_mass"] == 0.0
