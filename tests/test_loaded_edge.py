"""The loaded-edge rule (SolidsModel(loaded_edge=True), solids/strain_rate_operator.py): at the edge
of the material the averaged strain rates come from the stress-carrying neighbours only, and a
node's packing from its densest cell. Inside the material it is the default operator; at the
surface it lets the outermost loaded cells be held by the shear of the nodes beside them, so that a
slope below phi stands still instead of creeping at its edge."""
import numpy as np

from heap_runs import pours, wedge
from solids.strain_rate_operator import StrainRateOperator


def test_inside_the_material_the_rule_is_the_default_operator():
    """With every face known and every point loaded the averages run over all sub-points, as in B;
    with one cell empty, the node averages beside it skip that cell and stay means (rows sum to 1)."""
    op = StrainRateOperator(5, 4, 0.1, s_bottom=-1.0)
    rng = np.random.default_rng(3)
    e0 = op.wall_term(0.0, 0.0, rng.normal(), 0.0)
    B, e, complete = op.at_material(np.zeros(op.n_faces), np.ones(op.n_points, bool), e0)
    assert abs(B - op.B).max() < 1e-14
    assert np.allclose(e, e0, rtol=0, atol=1e-14)
    assert complete.all()
    carrying = np.ones(op.n_points, bool)
    carrying[2 * op.ny + 1] = False  # cell (2, 1) carries nothing
    B, e, complete = op.at_material(np.zeros(op.n_faces), carrying, e0)
    exx_n = B[op.n_cells:op.n_points]  # the averaged xx rows of the nodes
    node = op.n_cells + 2 * (op.ny + 1) + 1  # node (2, 1), a corner of the empty cell
    u_uniform = np.concatenate([np.arange(op.nx + 1).repeat(op.ny) * 0.1, np.zeros(op.n_v)])  # exx = 1 everywhere
    assert np.allclose(exx_n @ u_uniform, 1.0)  # still a mean of the cells' exx
    assert abs(B[node] - op.B[node]).max() > 0  # and not the full mean there


def test_max_to_nodes_takes_the_densest_adjacent_cell():
    op = StrainRateOperator(3, 2, 0.1)
    nu = np.array([[0.5, 0.0], [0.0, 0.0], [0.3, 0.6]])
    n = op.max_to_nodes(nu.ravel()).reshape(4, 3)
    assert n[0, 0] == n[1, 1] == n[0, 1] == 0.5 and n[2, 0] == 0.3 and n[3, 2] == 0.6 and n[1, 2] == 0.0


def mohr_coulomb_wedge(tmp_path, **kw):
    """A wedge at phi = 30 with n = 1.03 (the envelope is Mohr-Coulomb's to 3 %); its series."""
    return wedge(tmp_path, phi=30.0, n=1.03, **kw).series


def test_wedge_below_phi_is_at_rest_to_round_off_with_the_rule_and_creeps_without(tmp_path):
    """A 20 deg wedge at phi = 30 (n = 1.03: Mohr-Coulomb to 3 %) is statically admissible. Without
    the rule its outermost loaded cell has a stress-free neighbour, sigma_xx = 0 on that side under
    its own weight, and yields every step: measured 4.8e-3 m/s after 1 s at dx 0.025. With it:
    4.0e-10 m/s, at rest (< 1e-3 m/s) from 0.13 s. The slope is 20.59 deg against 19.63 at the
    start: the stress-free surface grains settle in the first 0.1 s (7e-2 m/s), then nothing moves."""
    held = mohr_coulomb_wedge(tmp_path / "rule", wedge_slope=20.0, loaded_edge=True)
    creeping = mohr_coulomb_wedge(tmp_path / "default", wedge_slope=20.0)
    assert held["max_speed"][-1] < 1e-8
    assert creeping["max_speed"][-1] > 1e-3
    assert abs(held["slope_angle"][-1] - 20.0) < 1.0


def test_wedge_above_phi_still_slumps_with_the_rule(tmp_path):
    """The rule holds what the yield set can hold and no more: a 40 deg wedge at phi = 30 fails.
    Measured at dx 0.025: 26.8 deg after 1 s, still moving at 0.27 m/s."""
    s = mohr_coulomb_wedge(tmp_path, wedge_slope=40.0, loaded_edge=True)
    assert s["max_speed"].max() > 0.1
    assert s["slope_angle"][-1] < 30.0


def test_six_phi_30_pours_come_to_rest_with_the_rule(tmp_path):
    """The pours of tests/test_heap.py's ensemble at phi = 30 (default pour, dx 0.025, output counts
    11-40): without the rule 3 of 6 are at rest within 1 s of the feed stopping (mean slope 31.4 deg);
    with it 6 of 6 (mean 31.5 deg, sd 2.1; 5 of 6 within 3 deg of phi). Measured with it at phi = 20
    and 40 (not asserted): 16.8 and 34.9 deg, at rest 6 and 5 of 6; the band is missed there."""
    slopes, at_rest = pours(tmp_path, 30.0, loaded_edge=True)
    assert at_rest == 6
    assert abs(np.mean(slopes) - 30.0) <= 3.0
