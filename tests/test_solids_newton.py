"""The semismooth-Newton method of multipliers (solids/augmented_newton.py) and ALG2
(solids/momentum_solve.py) solve the same convex step: from the same state they must give the same
velocities and the same wall force. Velocities are unique (the mass term makes the step strictly
convex); stresses inside rigid zones are not, so the comparison is on what follows from the
velocities. Passive earth pressure at dx = 0.1 m, n = 5 and the critical-state model, with a rough
floor (its shear through the ghost term) and a Coulomb wall (delta = 19.2 deg)."""
import numpy as np
import pytest

from cases import passive_earth_pressure as pep
from cases.settings import resolve


def _run(method, steps, tol, **settings):
    s = resolve(pep.SETTINGS, {"dx": 0.1, "tol": tol, **settings})
    _, model = pep.build(s)
    model.solver.method = method
    model.solver.max_iterations = 20000
    for _ in range(steps):
        model.advance(0.025)
        assert model.last["converged"], (method, model.time, model.last)
    return model


def _mass_weighted_gap(a, b):
    """sqrt(sum m |u_a - u_b|^2 / sum m) over the faces (m/s): the norm in which the step is strictly
    convex (the max over faces is dominated by the lightest faces at the surface)."""
    m = np.concatenate([a.mass_u.ravel(), a.mass_v.ravel()])
    d = np.concatenate([(a.grid_u - b.grid_u).ravel(), (a.grid_v - b.grid_v).ravel()])
    return float(np.sqrt((m * d * d).sum() / m.sum()))


@pytest.mark.parametrize("settings", [{}, {"model": "critical-state"}, {"wall_friction": 19.2}],
                         ids=["n5", "critical-state", "wall-friction"])
def test_newton_and_alg2_agree(settings):
    """ALG2's velocities approach Newton's as its tolerance tightens (its linear tail leaves an error
    some hundred times its stopping residual: 7e-5 m/s at tol 1e-6 in the critical-state step,
    measured), and the wall force agrees."""
    b = _run("newton", 1, 1e-7, **settings)
    gaps = []
    for tol in (1e-6, 2.5e-7):
        a = _run("alg2", 1, tol, **settings)
        gaps.append(_mass_weighted_gap(a, b))
    assert gaps[1] < 0.5 * gaps[0]
    assert gaps[1] <= 5e-3 * 0.05  # within 0.5 % of the wall speed
    fa, fb = a.wall_force["left"], b.wall_force["left"]
    assert fb[0] == pytest.approx(fa[0], rel=1e-4)
    assert abs(fb[1] - fa[1]) <= 1e-4 * abs(fa[0])
