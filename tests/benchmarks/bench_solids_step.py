"""Cost of a solids step, split by stage (script, not collected by pytest).

Passive-earth-pressure-like set-up: box 2.0 x 0.6 m, soil 0.5 m deep, nu0 = 0.53, rho_s = 3000,
phi = 31 deg, n = 5, C = 0.5 rho_s g (1 m), nu_min 0.4, nu_max 0.64; the left wall pushes at
+0.05 m/s. Stages are timed from outside with time.perf_counter by wrapping the functions that
solids/model.py and solids/momentum_solve.py call (no solver code is edited):
P2G = particles_to_grid, factorisation = scipy splu, ALG2 = the back-solves + projections loop
(solve time minus assembly and factorisation), assembly = the rest of PlasticMomentumSolver.solve
before splu, G2P = grid_to_particles.

    python tests/benchmarks/bench_solids_step.py [steps]
"""
import sys
import time
from collections import defaultdict

import twophase as tp  # first, before numpy: its one-thread OpenBLAS default
from solids.material import GranularMaterial
import solids.model as sm
import solids.momentum_solve as ms

T = defaultdict(float)


def timed(name, fn):
    def wrap(*a, **k):
        t0 = time.perf_counter()
        try:
            return fn(*a, **k)
        finally:
            T[name] += time.perf_counter() - t0
    return wrap


sm.particles_to_grid = timed("p2g", sm.particles_to_grid)
sm.grid_to_particles = timed("g2p", sm.grid_to_particles)
_splu = ms.spla.splu
_solve = ms.PlasticMomentumSolver.solve


class _SpluProxy:
    """Times splu itself and marks when the factorisation ends (assembly = start of solve .. splu)."""

    def splu(self, A, *a, **k):
        t0 = time.perf_counter()
        T["assembly"] += t0 - T["_solve_start"]
        lu = _splu(A, *a, **k)
        T["factor"] += time.perf_counter() - t0
        return lu

    def __getattr__(self, n):
        return getattr(ms.spla.__class__, n, None) or getattr(_spla_mod, n)


_spla_mod = ms.spla


class _SplaShim:
    def __getattr__(self, n):
        if n == "splu":
            return _SpluProxy().splu
        return getattr(_spla_mod, n)


def _timed_solve(self, *a, **k):
    t0 = time.perf_counter()
    T["_solve_start"] = t0
    a0, f0 = T["assembly"], T["factor"]
    out = _solve(self, *a, **k)
    total = time.perf_counter() - t0
    T["solve"] += total
    T["alg2"] += total - (T["assembly"] - a0) - (T["factor"] - f0)
    return out


ms.spla = _SplaShim()
ms.PlasticMomentumSolver.solve = _timed_solve


def scene(dx):
    rho, g = 3000.0, 9.81
    mat = GranularMaterial(density=rho, phi_deg=31, n=5, nu_min=0.4, nu_max=0.64, C=0.5 * rho * g * 1.0)
    walls = tp.Boundaries(left=tp.Wall(kind="free-slip", velocity=((0.0, 0.05, 0.0),)))
    return tp.Scene(solids=mat, domain=tp.Domain(2.0, 0.6, dx), boundaries=walls,
                    blocks=(tp.Block(0.0, 2.0, 0.0, 0.5, 0.53),), time=tp.TimeControl(end_time=10))


def run(dx, dt, steps, warm=3):
    m = sm.SolidsModel(scene(dx))
    for _ in range(warm):           # compile, first (cold-start) ALG2 solves
        m.advance(dt)
    T.clear()
    its = 0
    n_steps0 = m.step_count
    t0 = time.perf_counter()
    for _ in range(steps):
        m.advance(dt)
        its += m.last["iterations"]
    wall = time.perf_counter() - t0
    k = m.step_count - n_steps0
    return dict(dx=dx, dt=dt, unknowns=m.op.n_faces, particles=m.particles.count, steps=k, wall=wall / k,
                p2g=T["p2g"] / k, asm=T["assembly"] / k, fac=T["factor"] / k, alg2=T["alg2"] / k,
                its=its / steps, g2p=T["g2p"] / k, pps=m.particles.count * k / wall)


def main():
    steps = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    rows = [run(dx, dt, steps) for dx in (0.04, 0.02) for dt in (1e-3, 1e-4)]
    hdr = ("dx", "dt", "faces", "particles", "step ms", "P2G ms", "assembly ms", "factor ms", "ALG2 its",
           "ALG2 ms", "G2P ms", "particle-steps/s")
    print(" | ".join(hdr))
    for r in rows:
        print(" | ".join([f"{r['dx']:.2f}", f"{r['dt']:.0e}", str(r["unknowns"]), str(r["particles"]),
                          f"{1e3 * r['wall']:.1f}", f"{1e3 * r['p2g']:.2f}", f"{1e3 * r['asm']:.1f}",
                          f"{1e3 * r['fac']:.1f}", f"{r['its']:.1f}", f"{1e3 * r['alg2']:.1f}",
                          f"{1e3 * r['g2p']:.2f}", f"{r['pps']:.3g}"]))
    print("faces = velocity faces (u + v) of the grid; ALG2 ms = the iteration loop (back-solves + projections);"
          " the remainder of a step is gravity, walls, extension and bookkeeping")


if __name__ == "__main__":
    main()
