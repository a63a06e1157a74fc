"""The single-phase granular solver (solids/model.py) on coarse grids: rest, mass, free fall,
collapse, restart, refused walls."""
import math

import numpy as np
import pytest

import twophase as tp
from solids.material import GranularMaterial
from solids.model import SolidsModel
from twophase.errors import InputError

RHO, G = 3000.0, 9.81


def material(**kw):
    base = dict(density=RHO, phi_deg=31, n=5, nu_min=0.4, nu_max=0.64, C=0.5 * RHO * G)
    base.update(kw)
    return GranularMaterial(**base)


def layer_scene(model):
    return tp.Scene(solids=material(stress_model=model), domain=tp.Domain(0.4, 0.28, 0.04),
                    blocks=(tp.Block(0, 0.4, 0, 0.2, 0.53),), time=tp.TimeControl(end_time=1))


def collapse_scene(**kw):
    # a no-slip floor: on a frictionless floor no heap can stand (its base slides out)
    return tp.Scene(solids=material(phi_deg=30, **kw), domain=tp.Domain(0.6, 0.3, 0.05),
                    blocks=(tp.Block(0, 0.1, 0, 0.2, 0.55),), boundaries=tp.Boundaries(bottom=tp.Wall("no-slip")),
                    time=tp.TimeControl(end_time=2))


# --- (a) a stagnant layer on a floor -------------------------------------------------------------
# The critical-state model (p = p_c(nu) whatever the load) is left out: with nu0 = 0.53 its p_c is
# ~17 kPa against an overburden of ~3 kPa, so the layer is not at rest; it dilates upward (0.5 m/s
# after 12 ms) instead of settling.
@pytest.mark.parametrize("model", ["srivastava-sundaresan"])
def test_stagnant_layer_settles_and_carries_its_weight(model):
    m = SolidsModel(layer_scene(model))
    for _ in range(60):
        m.advance(2e-3)
    d = m.diagnostics()
    assert m.check() is None
    assert d["max_speed"] < 1e-4
    weight = float(m.particles.mass.sum()) * G
    assert d["force_y_bottom"] == pytest.approx(weight, rel=1e-2)
    # sigma_yy at the cell centres follows the overburden rho_s g int nu dz (the mass-based cell
    # fraction, midpoint rule)
    sxx, syy, szz, sxy = m.cell_stress()
    dx = m.grid.dx
    nu = m.mass_fraction
    i = m.grid.nx // 2
    for j in range(1, 4):                      # away from the floor cell, below the surface cells
        over = RHO * G * (0.5 * nu[i, j] + nu[i, j + 1:].sum()) * dx
        assert -syy[i, j] == pytest.approx(over, rel=2e-2), (j, syy[i, :], over)
    # laterally uniform
    assert np.allclose(syy[1:-1, 1:4], syy[i, 1:4], rtol=1e-2)


# --- (b), (d) the column collapse ----------------------------------------------------------------
@pytest.fixture(scope="module")
def collapse():
    """Run the collapse for at most 150 steps of dt <= 1e-2 s (or to 1.2 s), recording mass and nu."""
    m = SolidsModel(collapse_scene(), tol=1e-4, max_iterations=200)
    m0 = float(m.particles.mass.sum())
    hist = []
    for _ in range(150):
        if m.time >= 1.2:
            break
        m.advance(min(m.stable_dt(), 1e-2))
        P = m.particles
        hist.append((m.time, float(P.mass.sum()), float(P.nu.max()),
                     bool(np.isfinite(P.x).all() and np.isfinite(P.y).all() and np.isfinite(P.u).all()
                          and np.isfinite(P.v).all() and np.isfinite(P.nu).all()),
                     m.diagnostics()["max_speed"]))
    return m, m0, hist


def test_collapse_conserves_mass_keeps_nu_below_max_and_finite(collapse):
    m, m0, hist = collapse
    assert max(h[4] for h in hist) > 0.1            # the material did flow
    for t, mass, nu_max, finite, _ in hist:
        assert abs(mass - m0) <= 1e-12 * m0
        assert nu_max < m.material.nu_max
        assert finite
    assert m.check() is None


def test_collapse_ends_at_rest_with_a_slope_near_phi(collapse):
    m, m0, hist = collapse
    assert m.time >= 1.2, f"the run stalled at t={m.time:.4g} s (last dt {hist[-1][0] - hist[-2][0]:.3g} s)"
    assert m.diagnostics()["max_speed"] < 1e-2
    P = m.particles
    # surface heights in bins of one cell; the slope of the least-squares line through the flank
    # (the bins between 20% and 80% of the deposit's height: the crest and the one-cell toe step
    # are resolution, not repose). At dx = 0.05 m the column is two cells wide, hence the band.
    dx = m.grid.dx
    edges = np.arange(0.0, P.x.max() + dx, dx)
    h = np.array([P.y[(P.x >= a) & (P.x < a + dx)].max(initial=0.0) for a in edges[:-1]])
    flank = (h > 0.2 * h.max()) & (h < 0.8 * h.max())
    assert flank.sum() >= 3
    fit = np.polyfit(edges[:-1][flank] + 0.5 * dx, h[flank], 1)
    slope = math.degrees(math.atan(-fit[0]))
    assert 30.0 - 8.0 <= slope <= 30.0 + 8.0


# --- (c) free fall ---------------------------------------------------------------------------------
@pytest.mark.parametrize("nu", [0.35, 0.55], ids=["below-nu-min", "dense"])
def test_free_fall_accelerates_at_g(nu):
    sc = tp.Scene(solids=material(), domain=tp.Domain(0.4, 0.8, 0.04),
                  blocks=(tp.Block(0.12, 0.28, 0.5, 0.66, nu),), time=tp.TimeControl(end_time=1))
    m = SolidsModel(sc)
    dt, steps = 2e-3, 5
    y0 = m.particles.y.copy()
    for _ in range(steps):
        m.advance(dt)
    t = dt * steps
    P = m.particles
    assert np.all(np.abs(P.v - (-G * t)) <= 1e-9 * G * t)
    assert np.all(np.abs(P.u) <= 1e-9 * G * t)
    # symplectic Euler: y = y0 - g dt^2 k(k+1)/2
    assert np.allclose(P.y, y0 - G * dt * dt * steps * (steps + 1) / 2, rtol=0, atol=1e-12)
    assert np.all(P.nu == pytest.approx(nu, rel=1e-12))


# --- (e) restart -------------------------------------------------------------------------------------
def test_restart_from_state_is_bit_for_bit():
    sc = collapse_scene()
    a = SolidsModel(sc, tol=1e-4, max_iterations=60)
    for _ in range(3):
        a.advance(4e-3)
    st = {k: np.array(v, copy=True) for k, v in a.get_state().items()}
    for _ in range(3):
        a.advance(4e-3)
    b = SolidsModel(sc, tol=1e-4, max_iterations=60)
    b.set_state(st)
    for _ in range(3):
        b.advance(4e-3)
    assert a.diagnostics()["max_speed"] > 0.01
    for f in ("x", "y", "u", "v", "cu", "cv", "mass", "nu"):
        assert np.array_equal(getattr(a.particles, f), getattr(b.particles, f)), f
    assert np.array_equal(a.solver.lam, b.solver.lam)
    assert a.time == b.time and a.step_count == b.step_count


# --- (f) refused walls -------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", ["inflow", "periodic"])
def test_bad_wall_kind_for_solids_raises_input_error(kind):
    walls = tp.Boundaries(left=tp.Wall(kind=kind), right=tp.Wall(kind=kind)) if kind == "periodic" else \
        tp.Boundaries(top=tp.Wall(kind=kind))
    sc = tp.Scene(solids=material(), domain=tp.Domain(0.4, 0.28, 0.04), boundaries=walls,
                  blocks=(tp.Block(0, 0.4, 0, 0.2, 0.53),))
    with pytest.raises(InputError, match="solids wall"):
        SolidsModel(sc)
