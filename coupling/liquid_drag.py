"""The drag and the liquid's pressure on the grains, implicit in the solids velocity.

Two-fluid equations on the faces of the MAC grid (docs/settling.md, "The coupled step"), with the
solids fraction nu and the liquid fraction eps = 1 - nu:

    rho_s nu (u_s - U_s)/dt  = -nu d p  + beta (u_f - u_s) + f_sigma          (solids, U_s = u_s^n + dt g)
    rho_f eps (u_f - U_f)/dt = -eps d p - beta (u_f - u_s)                    (liquid, U_f = u_f^n + dt g)
    nu u_s + eps u_f = q,     div q = 0                                       (the mixture's volume flux)

beta from a drag law (coupling/drag.py), f_sigma the frictional stress's force (solids/). The step
splits them in two, each exact where the other is still:

1. The mixture's volume flux q and the liquid pressure p (fluid/variable_density.py: implicit
   viscosity and restoring buoyancy, a projection): where the grains carry no stress from the sum of
   the two momentum equations (the drag cancels), rho_mix (q - q^n)/dt = -grad p + mu lap q + rho_mix g;
   on the faces of cells whose skeleton carried stress in the last step from the liquid's momentum
   through the skeleton at its last velocity (Darcy with inertia; implicit_terms gives D and R).
2. With q known the liquid velocity is u_f = (q - nu u_s)/eps on each face, and the liquid's
   momentum gives the pressure gradient there; put into the solids' equation it leaves one linear
   relation per face,

       A (u_s - u*) = f_sigma / V,      A = a_s + (nu^2 a_f + beta)/eps^2,
       u* = [a_s U_s + (nu a_f/eps)(q/eps - U_f) + (beta/eps^2) q] / A,

   a_s = rho_s nu/dt, a_f = rho_f eps/dt: the inertia of the grains, of the liquid they displace and
   of the drag. The frictional momentum solve takes M = V dt A and u* instead of the grains' mass and
   velocity (solids/exchange.py), so the drag is implicit however short the grains' relaxation time
   rho_s d^2/(18 mu) is against dt. At rest in a suspension (q = 0, f_sigma = 0) it gives the batch
   settling speed (rho_s - rho_f) g nu eps^2/beta, u_t (1 - nu)^n for Richardson & Zaki's drag; in a
   bed carried by its skeleton, Darcy's law for the liquid squeezed out of it.

The drag laws that depend on the slip speed take it from the last step (a Picard lag).
"""
from __future__ import annotations

import math

import numpy as np

from .drag import stokes_speed

FRACTION_CAP = 0.99  # the face solids fraction is read as at most this, so that eps > 0 on every face


def dilute_terminal_speed(drag, d, rho_s, rho_f, mu_f, g):
    """The settling speed (m/s) of a lone grain under ``drag``: the root of beta(nu, u) u = (rho_s -
    rho_f) g nu as nu -> 0, by bisection up to Stokes' speed (every law's drag is at least Stokes')."""
    nu = 1e-9
    weight = (rho_s - rho_f) * g * nu
    hi = stokes_speed(d, rho_s, rho_f, mu_f, g) / 0.9  # Di Felice's Dallavalle limit is 0.96 of Stokes'
    lo = 0.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if float(drag(nu, mid, d, rho_f, mu_f)) * mid > weight:
            hi = mid
        else:
            lo = mid
    return hi


class LiquidDrag:
    """The exchange of solids/exchange.py for grains in a liquid (its module docstring).

    grid, flow        the StaggeredGrid and the fluid.variable_density.VariableDensityFlow of q
    solids_density    rho_s (kg/m^3); liquid: a fluid.material.FluidMaterial (rho_f, mu)
    drag              a drag law (coupling/drag.py), called beta(nu, slip, d, rho_f, mu_f)
    diameter          d (m); gravity (g_x, g_y) (m/s^2)
    """

    STATE = ("q", "liquid_velocity", "solids_velocity", "pressure", "carried")

    def __init__(self, grid, flow, solids_density, liquid, drag, diameter, gravity):
        self.grid, self.flow = grid, flow
        self.rho_s, self.rho_f, self.mu = float(solids_density), float(liquid.density), float(liquid.viscosity)
        self.drag, self.d = drag, float(diameter)
        self.gravity = (float(gravity[0]), float(gravity[1]))
        self.n_u = (grid.nx + 1) * grid.ny
        n = self.n_u + grid.nx * (grid.ny + 1)
        self.g_face = np.concatenate([np.full(self.n_u, self.gravity[0]), np.full(n - self.n_u, self.gravity[1])])
        self.terminal = dilute_terminal_speed(drag, self.d, self.rho_s, self.rho_f, self.mu, math.hypot(*gravity))
        self.q = np.zeros(n)  # the mixture's volume flux on the faces (m/s)
        self.liquid_velocity = np.zeros(n)  # u_f (m/s)
        self.solids_velocity = np.zeros(n)  # u_s (m/s), as the last momentum solve left it
        self.pressure = np.zeros((grid.nx, grid.ny))  # the liquid pressure at the cells (Pa)
        self.carried = np.zeros((grid.nx, grid.ny))  # 1 where a cell's skeleton carried stress in the last step
        self.pending = None
        self.pressure_failures = 0

    def _split(self, a):
        g = self.grid
        return a[:self.n_u].reshape(g.nx + 1, g.ny), a[self.n_u:].reshape(g.nx, g.ny + 1)

    def face_values(self, cells, combine):
        """A cell field on the faces, ``combine`` (np.maximum or a mean) of the two cells a face
        parts (the one cell inside at a wall), as one array in the solids' face order."""
        pad_x = np.concatenate([cells[:1], cells, cells[-1:]], axis=0)
        pad_y = np.concatenate([cells[:, :1], cells, cells[:, -1:]], axis=1)
        return np.concatenate([combine(pad_x[1:], pad_x[:-1]).ravel(), combine(pad_y[:, 1:], pad_y[:, :-1]).ravel()])

    def implicit_terms(self, model, mass, u_star, dt):
        V = self.grid.dx ** 2
        grains = mass > 0
        # Two fractions per face. The packing of the grains there (the densest of its two cells'
        # particle packings, as the solids' edge rule reads a node): it sets a grain's hindrance, so
        # that a grain at the top of a suspension settles as fast as those below it (with a mean over
        # the empty cell above it settled faster, converged onto them and packed them past nu0, an
        # unstable stratification). And the cells' solids fraction (solids/model.py stage 1, the
        # particles' packing where a cell is at least half filled), for the mixture's density: the
        # mass per face would follow the bunching of particles moved by interpolated velocities,
        # which the buoyancy amplified (docs/settling.md).
        packing = np.divide(model.mass_fraction, model.fill, out=np.zeros_like(model.fill), where=model.fill > 0)
        nu = np.where(grains, np.minimum(self.face_values(packing, np.maximum), FRACTION_CAP), 0.0)
        eps = 1.0 - nu
        nu_cells = np.minimum(model.nu, FRACTION_CAP)
        amount = np.where(grains, self.face_values(nu_cells, lambda a, b: 0.5 * (a + b)), 0.0)
        slip = np.abs(self.liquid_velocity - self.solids_velocity)
        beta = np.zeros_like(nu)
        beta[grains] = self.drag(nu[grains], slip[grains], self.d, self.rho_f, self.mu)
        # 1. the mixture's volume flux: D q = R - grad p per face, with
        #    where the grains carry no stress: the summed momenta, D = rho_mix/dt, R = rho_mix (q^n/dt + g);
        #    on a face of a cell whose skeleton carried stress in the last step: the liquid's momentum
        #    through that skeleton at its last velocity u_s^n (Darcy with the liquid's inertia),
        #    D = rho_f/(eps dt) + beta/eps^2, R = rho_f (nu u_s^n/eps + u_f^n)/dt + beta u_s^n/eps^2 + rho_f g.
        #    The skeleton's stress then never enters this step: as an explicit force it made the step
        #    unstable once a bed formed, its response to q being the drag (docs/settling.md).
        rho_mix = self.rho_s * amount + self.rho_f * (1.0 - amount)
        bed = (self.face_values(self.carried, np.maximum) > 0) & grains
        u_s0, u_f0 = self.solids_velocity, self.liquid_velocity
        D = np.where(bed, self.rho_f / (eps * dt) + beta / eps ** 2, rho_mix / dt)
        R = np.where(bed, self.rho_f * (nu * u_s0 / eps + u_f0) / dt + beta * u_s0 / eps ** 2 + self.rho_f * self.g_face,
                     rho_mix * (self.q / dt + self.g_face))
        rho_eff = D * dt  # the step's "density": D q^n + rho_eff g + f = R
        force = R - D * self.q - rho_eff * self.g_face
        qu, qv = self._split(self.q)
        ru, rv = self._split(rho_eff)
        fu, fv = self._split(force)
        rho_cells = self.rho_s * nu_cells + self.rho_f * (1.0 - nu_cells)
        qu, qv, p = self.flow.step(qu, qv, ru, rv, fu, fv, self.gravity, dt, p0=self.pressure, rho_cells=rho_cells,
                                   velocity_scale=self.terminal)
        q = np.concatenate([qu.ravel(), qv.ravel()])
        # 2. the solids' momentum with the drag and the liquid's pressure, per face
        a_s, a_f = self.rho_s * nu / dt, self.rho_f * eps / dt
        u_f_hat = self.liquid_velocity + dt * self.g_face
        A = a_s + (nu * nu * a_f + beta) / eps ** 2
        target = np.where(grains, (a_s * u_star + (nu * a_f / eps) * (q / eps - u_f_hat) + beta / eps ** 2 * q)
                          / np.where(grains, A, 1.0), u_star)
        # the face's grains at their packing: their mass times the ratio of A to their own inertia a_s
        inertia = np.where(grains, mass * A / np.where(grains, a_s, 1.0), mass)
        self.pending = {"q": q, "pressure": p, "amount": amount,
                        "pressure_converged": self.flow.pressure_converged}
        rho_scale = float((inertia / V).max()) if inertia.size else self.rho_s
        return inertia, target, max(rho_scale, self.rho_s), self.speed_bound()

    def after_solve(self, model, u):
        pe = self.pending
        nu, q = pe["amount"], pe["q"]
        pe["solids_velocity"] = u.copy()
        n_cells = self.grid.nx * self.grid.ny
        pe["carried"] = model.solver.active[:n_cells].reshape(self.grid.nx, self.grid.ny).astype(np.float64)
        pe["liquid_velocity"] = (q - nu * u) / (1.0 - nu)

    def accept(self):
        pe = self.pending
        for k in self.STATE:
            setattr(self, k, pe[k])
        if not pe["pressure_converged"]:
            self.pressure_failures += 1
        self.pending = None

    def speed_bound(self):
        return self.terminal + float(np.abs(self.q).max())

    # --- for the coupled model's output and restarts ----------------------------------------------
    def face_fields(self, name):
        return self._split(getattr(self, name))

    def get_state(self):
        return {f"liquid/{k}": np.array(getattr(self, k)) for k in self.STATE}

    def set_state(self, st):
        for k in self.STATE:
            setattr(self, k, np.array(st[f"liquid/{k}"], dtype=np.float64))
