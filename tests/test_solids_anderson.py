"""Anderson acceleration of the ALG2 fixed point (solids/momentum_solve.Anderson): on a linear
contraction it reaches the fixed point in far fewer iterations than the plain map, and its
safeguard hands back the plain iterate whenever an extrapolation made the residual grow."""
import numpy as np

from solids.momentum_solve import Anderson


def contraction(n=60, rate=0.97, seed=1):
    rng = np.random.default_rng(seed)
    Q, _ = np.linalg.qr(rng.normal(size=(n, n)))
    A = Q @ np.diag(np.linspace(-rate, rate, n)) @ Q.T
    b = rng.normal(size=n)
    return A, b, np.linalg.solve(np.eye(n) - A, b)


def iterations_to(tol, A, b, x_star, m):
    x = np.zeros_like(b)
    acc = Anderson(m) if m else None
    for k in range(1, 5000):
        g = A @ x + b
        x = acc.step(x, g) if acc else g
        if np.linalg.norm(x - x_star) <= tol * np.linalg.norm(x_star):
            return k
    return 5000


def test_anderson_reaches_the_fixed_point_much_sooner():
    A, b, x_star = contraction()
    plain = iterations_to(1e-8, A, b, x_star, 0)
    accel = iterations_to(1e-8, A, b, x_star, 5)
    assert plain > 400  # rate 0.97: ln(1e-8)/ln(0.97) ~ 600
    assert accel < plain / 2.5  # measured: 186 against 588 (depth 5; 87 at depth 10)


def test_safeguard_returns_the_plain_iterate_when_the_residual_grows():
    acc = Anderson(3)
    x0, g0 = np.zeros(4), np.ones(4)
    acc.step(x0, g0)  # residual |f| = 2
    x1, g1 = np.full(4, 0.5), np.full(4, 0.9)  # |f| = 0.8: accepted, history of one difference
    out = acc.step(x1, g1)
    assert not np.allclose(out, g1)  # extrapolated
    x2, g2 = np.full(4, 3.0), np.full(4, -3.0)  # |f| = 12 > 0.8: worse
    out = acc.step(x2, g2)
    assert np.array_equal(out, g2) and acc.resets == 1
