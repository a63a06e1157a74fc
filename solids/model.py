"""The single-phase PIC granular solver: one step as an explicit ordered list of stages.

    1. particles -> grid      mass, APIC momentum, bulk volume; solids fraction nu per cell (a cell
                              filled less than FULL_CELL_FILL by its particles' bulk volume has its mass
                              spread over that share, so the fringe beyond a surface stays loose); the
                              face velocities start from the last solved ones carried with the material
                              (solids/velocity_memory.py), the particles' P2G where none reaches
    2. gravity                u* = u_old + dt g on every face that carries mass
    3. walls                  prescribed face velocities (walls, pistons), ghost rules, friction
    4. frictional momentum    the implicit rigid-plastic step (solids/momentum_solve.py), with the
                              yield set from p_c(nu) of report eq. 5 at cells and nodes; which points
                              carry stress at an edge: solids/strain_rate_operator.py; stress-free
                              material touching a no-slip wall moves with it (solids/walls.py); in a
                              liquid the drag and the liquid's pressure enter it as each face's
                              inertia and target (solids/exchange.py)
    5. grid -> particles      velocity and APIC gradient; x_p += dt v_p; the packing nu_p by the
                              continuity equation with the bounds of solids/packing.py, a stressed
                              cell's compaction taken by its loosest particles first
    6. walls again            particles that crossed an opening leave (solids/outflow.py), the
                              others are put back inside walls and pistons; overlapping bulk volumes
                              are moved apart (solids/spacing.py)

It implements twophase.model.Model. The time step is the particle CFL limit
(|v|max dt + |g| dt^2 <= cfl dx; in a liquid |v|max dt <= cfl dx with the grains' terminal speed
counted in |v|max) and a compaction limit that keeps every nu_p below nu_max through
the continuity equation itself: a step whose predicted compaction would take a particle past a
fraction of its remaining gap to nu_max is subdivided; a step that still ends at or beyond nu_max is
undone and retried at a quarter of the step, and after repeated failure the run stops with a
BlowUpError naming the place (the last good state is kept by the caller).
"""
from __future__ import annotations

import math

import numpy as np

from twophase.errors import BlowUpError, InputError
from twophase.model import NO_SOLVE, Field, SolverStatus

from .continuity import particle_divergence
from .critical_pressure import critical_pressure_cells
from .free_surface import extend_velocity
from .momentum_solve import PlasticMomentumSolver, WallFriction
from .outflow import Outflow
from .particles import Particles, seed_block
from .strain_rate_operator import StrainRateOperator
from .stress_constants import stress_constants
from .transfers import fill_ghosts, grid_to_particles, particles_to_grid
from .packing import cell_packing, compact_loose, packing_after_step
from .spacing import TOLERANCE as SPACING_TOLERANCE
from .spacing import displace_particles, spacing_displacement
from .velocity_memory import advected_velocity
from .walls import (SIDES, clamp_particles, face_walls, friction_faces, ghost_sign, hold_unstressed_at_no_slip,
                    prescribed_faces, wall_velocities)

FULL_CELL_FILL = 0.5  # a cell whose particles fill at least this share of it has their packing (stage 1)
FRINGE_MASS_FRACTION = 0.1  # faces lighter than this share of a face at nu_min are surface fringe
STALL_FRACTION = 1e-6  # a compaction-limited substep this much shorter than asked for stops the run
MEMORY_KEYS = ("u", "v", "had_mass_u", "had_mass_v", "dt")  # the velocity memory in the restart state
COMPACTION_FRACTION = 0.5  # largest share of the remaining log-gap ln(nu_max/nu_p) one step may close


class SolidsModel:
    """Single-phase granular material of a scene (scene.solids, scene.blocks, scene.boundaries).

    The scene gives the physics (material, walls, blocks); the rest is the numerical resolution:
    penalty: the augmented-Lagrangian parameter r as a multiple of rho_s nu_max dx^2 / dt (Pa s);
    tol, max_iterations: the stopping rule of the momentum solve (momentum_solve.PlasticMomentumSolver);
    method: the momentum solver, "alg2" or "newton" (solids/momentum_solve.py, solids/augmented_newton.py);
    particles: the initial particles (None: seeded from scene.blocks at scene.particles_per_cell);
    feed: a solids.feed.Feed, the source of new particles (None: none);
    exchange: the momentum exchange with a liquid around the grains (solids/exchange.py; None: dry).
    The method is the same in every scene; its stages are in the module docstring.
    """

    def __init__(self, scene, penalty=10.0, tol=1e-4, max_iterations=10000, method="alg2",
                 particles: Particles | None = None, feed=None, exchange=None):
        self.scene = scene
        self.exchange = exchange  # solids.exchange.MomentumExchange with a second phase, or None (dry)
        self.feed = feed  # a solids.feed.Feed (or None): the only source of new particles
        self.carried_velocity = None  # (u, v, had_mass_u, had_mass_v, dt) of the last solve (None before it)
        self._status = NO_SOLVE  # how the last advance()'s momentum solves ended
        self.grid = scene.grid()
        self.material = scene.solids
        self.gravity = np.array(scene.gravity)
        self.time = 0.0
        self.step_count = 0
        self.penalty = penalty
        for side in SIDES:
            kind = scene.boundaries.side(side).kind
            if kind not in ("free-slip", "no-slip", "friction", "outflow"):
                raise InputError(f"boundaries.{side}.kind = {kind!r} is not a solids wall: use free-slip, no-slip, "
                                 "friction or outflow")
        self.outflow = Outflow(self.grid, scene.boundaries)  # openings, discharged mass
        for k, block in enumerate(scene.blocks):
            if not block.nu < self.material.nu_max:
                raise InputError(f"blocks[{k}].nu = {block.nu!r} is out of range: valid 0 < nu < solids.nu_max = "
                                 f"{self.material.nu_max!r}")
        if particles is None:
            parts = [seed_block(b, self.grid.dx, scene.particles_per_cell, self.material.density) for b in scene.blocks]
            particles = Particles.empty()
            for p in parts:
                particles = particles.append(p)
        self.particles = particles
        self.initial_mass = float(self.particles.mass.sum())
        b = scene.boundaries
        self.signs = {s: ghost_sign(b.side(s).kind) for s in SIDES}
        g = self.grid
        self.op = StrainRateOperator(g.nx, g.ny, g.dx, self.signs["left"], self.signs["right"],
                                     self.signs["bottom"], self.signs["top"])
        self.solver = PlasticMomentumSolver(self.op, stress_constants(self.material).yield_set(), tol=tol,
                                            max_iterations=max_iterations, method=method)
        # e0 of a unit tangential velocity of each wall alone, for the wall shear (fixed by the grid)
        self.unit_wall_terms = {s: self.op.wall_term(*(1.0 if t == s else 0.0 for t in SIDES)) for s in SIDES}
        self.offsets = {s: 0.0 for s in SIDES}
        self.last = {}
        self.wall_force = {s: (0.0, 0.0) for s in SIDES}
        self._grid_state()

    # --- stage 1 ----------------------------------------------------------------------------
    def _grid_state(self):
        g, P, rho = self.grid, self.particles, self.material.density
        if getattr(self, "particle_divergence", None) is None or self.particle_divergence.shape != P.x.shape:
            self.particle_divergence = np.zeros(P.count)  # (div v)_p of the last step (1/s)
        mu, pu, mv, pv, mc, vc = particles_to_grid(P.x, P.y, P.u, P.v, P.cu, P.cv, P.mass, P.volume(rho),
                                                   g.dx, g.nx, g.ny, -1.0, -1.0, self.outflow.fold_masks)
        self.mass_u, self.mass_v = mu, mv
        self.vel_u = np.divide(pu, mu, out=np.zeros_like(pu), where=mu > 0)
        self.vel_v = np.divide(pv, mv, out=np.zeros_like(pv), where=mv > 0)
        memory = self.carried_velocity
        if memory is not None:  # the last solved velocity carried with the material (solids/velocity_memory.py)
            uo, vo, ok_u, ok_v = advected_velocity(*memory[:4], self.grid.dx, memory[4])
            np.copyto(self.vel_u, uo, where=ok_u & (mu > 0))
            np.copyto(self.vel_v, vo, where=ok_v & (mv > 0))
        self.mass_fraction = mc / (rho * g.cell_volume)  # solids volume per cell volume (mass-based)
        self.fill = vc / g.cell_volume  # the particles' bulk volume per cell volume
        self.nu = np.divide(mc / rho, np.maximum(vc, FULL_CELL_FILL * g.cell_volume), out=np.zeros_like(mc))
        np.minimum(self.nu, np.divide(mc / rho, vc, out=np.zeros_like(mc), where=vc > 0), out=self.nu)

    # --- the step -----------------------------------------------------------------------------
    def stable_dt(self) -> float:
        """CFL: |v|max dt + |g| dt^2 <= cfl dx, with the wall speeds counted in |v|max; and the
        compaction limit on nu_p."""
        P, dx = self.particles, self.grid.dx
        cfl = self.scene.time.cfl
        vmax = float(np.sqrt(P.u ** 2 + P.v ** 2).max()) if P.count else 0.0
        for Un, Ut in wall_velocities(self.scene.boundaries, self.time).values():
            vmax = max(vmax, abs(Un), abs(Ut))
        gabs = float(np.hypot(*self.gravity))
        if self.exchange is not None:  # in a liquid the drag, not free fall, bounds the grains' speed
            vmax, gabs = max(vmax, self.exchange.speed_bound()), 0.0
        if gabs > 0:
            dt = (-vmax + math.sqrt(vmax * vmax + 4 * gabs * cfl * dx)) / (2 * gabs)
        else:
            dt = cfl * dx / max(vmax, 1e-12)
        h = self._compaction_dt()
        if h < STALL_FRACTION * dt:
            self._raise_stall(h)
        return min(dt, h)

    def _raise_stall(self, h):
        P = self.particles
        k = int(P.nu.argmax())
        raise BlowUpError(
            f"solids step stalled at t={self.time:.6g} s: the particle at x={P.x[k]:.4g} m, y={P.y[k]:.4g} m "
            f"has nu = {P.nu[k]:.6f}, so close to nu_max={self.material.nu_max} that the compaction limit "
            f"asks for a step of {h:.3g} s; likely cause: compaction concentrated on a few particles "
            "(coarser dx, more particles per cell, or the critical-state model)")

    def stressed_particles(self):
        """Which particles were in a cell that carried stress at the last step (bool per particle),
        or None before the first step with particles (and after a restart from a file without it)."""
        st = getattr(self, "particle_stressed", None)
        return st if st is not None and st.shape == (self.particles.count,) else None

    def _compaction_dt(self) -> float:
        P, nu_max = self.particles, self.material.nu_max
        if not P.count:
            return math.inf
        div = self.particle_divergence
        m = div < 0
        stressed = self.stressed_particles()
        if stressed is not None:
            m &= stressed | (P.nu < self.material.nu_min)
        if not m.any():
            return math.inf
        nu_ref = P.nu[m]
        if stressed is not None:
            # a stressed particle packs no further than its cell's mean packing (solids/packing.py)
            g = self.grid
            ic, jc = g.cell_of(P.x[m], P.y[m])
            grp = stressed[m]
            if grp.any():
                nu_ref[grp] = cell_packing((ic * g.ny + jc)[grp], nu_ref[grp], P.mass[m][grp], g.nx * g.ny)
        gap = np.log(nu_max / nu_ref)
        return float(COMPACTION_FRACTION * (gap / -div[m]).min())

    def advance(self, dt: float) -> None:
        """Advance by dt (s), in substeps if the compaction limit asks for them."""
        remaining = dt
        self._status = NO_SOLVE
        while remaining > 1e-14 * max(dt, 1e-300):
            h = min(remaining, self._compaction_dt())
            if h < STALL_FRACTION * dt:
                self._raise_stall(h)
            self._step_with_retry(h)
            remaining -= h
            if self.last:  # fold this substep's solve into the step's status
                last = self.last
                self._status = self._status.then(last["iterations"], last["residual"], last["converged"])

    def solver_status(self) -> SolverStatus:
        """How the momentum solves of the last advance() ended (twophase.model.SolverStatus)."""
        return self._status

    def _step_with_retry(self, dt):
        nu_max = self.material.nu_max
        for attempt in range(4):
            saved = (self.particles.copy(), self.solver.lam.copy(), self.solver.gamma.copy(), dict(self.offsets),
                     self.particle_divergence.copy(), getattr(self, "particle_stressed", None),
                     self.carried_velocity)
            saved_outflow = self.outflow.get_state()
            self._step(dt)
            P = self.particles
            bad = ~np.isfinite(P.x) | ~np.isfinite(P.u) | ~np.isfinite(P.v) | (P.nu >= nu_max)
            if not bad.any():
                if self.exchange is not None:
                    self.exchange.accept()
                self.time += dt
                self.step_count += 1
                if self.feed is not None:
                    st = self.stressed_particles()
                    if st is not None:  # a rising or choked inlet
                        self.feed.follow(self.particles.x, self.particles.y, st, self.time)
                    self._add_particles(self.feed.insert(self.time))
                return
            k = int(np.flatnonzero(bad)[0])
            where = f"particle at x={P.x[k]:.4g} m, y={P.y[k]:.4g} m"
            (self.particles, self.solver.lam, self.solver.gamma, self.offsets, self.particle_divergence,
             self.particle_stressed, self.carried_velocity) = saved
            self.outflow.set_state(saved_outflow)
            self._grid_state()
            dt *= 0.25
        raise BlowUpError(f"solids step failed at t={self.time:.6g} s near the {where}: "
                          f"nu reached nu_max={nu_max} or the velocity became non-finite even at dt={dt * 4:.3g} s; "
                          "likely cause: a compaction faster than the step resolves (reduce dt or the wall speed)")

    def _step(self, dt):
        g, P, mat, op = self.grid, self.particles, self.material, self.op
        self.last = {}
        if not P.count:  # nothing to move (all left through an opening, or a feed yet to deliver)
            return
        t_new = self.time + dt
        self._grid_state()
        # stage 2: gravity
        gx, gy = self.gravity
        us = np.where(self.mass_u > 0, self.vel_u + dt * gx, 0.0)
        vs = np.where(self.mass_v > 0, self.vel_v + dt * gy, 0.0)
        # stage 3: walls at the end of the step
        vel = wall_velocities(self.scene.boundaries, t_new)
        for s in SIDES:
            self.offsets[s] = max(self.offsets[s] + dt * vel[s][0], 0.0)
        fix_u, val_u, fix_v, val_v = prescribed_faces(g, self.scene.boundaries, self.offsets, vel)
        self.outflow.free_faces(fix_u, val_u, fix_v, val_v)
        fixed = np.concatenate([fix_u.ravel(), fix_v.ravel()])
        u_fixed = np.concatenate([val_u.ravel(), val_v.ravel()])
        mass = np.concatenate([self.mass_u.ravel(), self.mass_v.ravel()])
        u_star = np.concatenate([us.ravel(), vs.ravel()])
        e0 = op.wall_term(vel["left"][1], vel["right"][1], vel["bottom"][1], vel["top"][1])
        fr = self.outflow.filter_friction(friction_faces(g, self.scene.boundaries, vel, self.offsets))
        friction = WallFriction(*fr) if len(fr[0]) else None
        # stage 4: the rigid-plastic momentum solve
        nu_c = self.nu.ravel()
        # a node's packing: the densest of its cells, so that a node on the material's edge has the
        # packing of the material, not a mean with the empty cells (solids/strain_rate_operator.py)
        nu_n = op.max_to_nodes(nu_c)
        nu_pts = np.concatenate([nu_c, nu_n])
        p_c, slope = critical_pressure_cells(nu_pts, mat)
        kappa = dt * nu_pts * slope  # compaction stiffness of p_c(nu^{n+1}) (Pa s), critical-state model
        p_c[self.outflow.free_points] = 0.0  # the line of an opening is a free surface
        rho_b = mat.density * mat.nu_max
        r = self.penalty * rho_b * g.dx ** 2 / dt
        wall_speed = max(max(abs(a), abs(b)) for a, b in vel.values())
        vscale = float(np.hypot(*self.gravity)) * dt + wall_speed
        floor = FRINGE_MASS_FRACTION * mat.density * mat.nu_min * g.cell_volume
        inertia, target = mass, u_star
        if self.exchange is not None:
            # the drag and the liquid's pressure, implicit in the solids velocity (solids/exchange.py);
            # every grain in a suspension is material, none is a surface fringe
            inertia, target, rho_scale, v_drag = self.exchange.implicit_terms(self, mass, u_star, dt)
            r = self.penalty * rho_scale * g.dx ** 2 / dt
            vscale, floor = v_drag + wall_speed, 0.0
        u, stats, solved = self.solver.solve(inertia, target, fixed, u_fixed, p_c, e0, dt, r, friction,
                                             velocity_scale=vscale, mass_floor=floor, kappa_points=kappa)
        # stress-free material touching a no-slip wall moves with it (solids/walls.py)
        hold_unstressed_at_no_slip(u[:op.n_u].reshape(g.nx + 1, g.ny), u[op.n_u:].reshape(g.nx, g.ny + 1),
                                       self.solver.active[:op.n_cells].reshape(g.nx, g.ny), self.signs, vel)
        u = extend_velocity(g, u, solved, ~fixed)  # fringe faces and a few layers of air, from the material
        if self.exchange is not None:
            self.exchange.after_solve(self, u)
        react = self.solver.reaction(inertia, u, target, dt)
        self._record_forces(react)
        rate = mass * (u - np.concatenate([self.vel_u.ravel(), self.vel_v.ravel()])) / dt
        self.momentum_rate = (float(rate[:op.n_u].sum()), float(rate[op.n_u:].sum()))  # d(grid momentum)/dt
        self.last = {"iterations": stats.iterations, "converged": stats.converged, "residual": stats.residual,
                     "dt": dt}
        # stage 5: grid -> particles
        n_u = op.n_u
        ug = u[:n_u].reshape(g.nx + 1, g.ny)
        vg = u[n_u:].reshape(g.nx, g.ny + 1)
        self.grid_u, self.grid_v = ug, vg
        # the next step's start velocity: this one, carried with the material (solids/velocity_memory.py)
        self.carried_velocity = (ug.copy(), vg.copy(), self.mass_u > 0, self.mass_v > 0, dt)
        s = self.signs
        u_pad = fill_ghosts(ug, False, True, ((-1.0, vel["left"][0]), (-1.0, -vel["right"][0])),
                            ((s["bottom"], vel["bottom"][1]), (s["top"], vel["top"][1])))
        v_pad = fill_ghosts(vg, True, False, ((s["left"], vel["left"][1]), (s["right"], vel["right"][1])),
                            ((-1.0, vel["bottom"][0]), (-1.0, -vel["top"][0])))
        self.outflow.open_ghosts(u_pad, v_pad)
        grid_to_particles(P.x, P.y, u_pad, v_pad, g.dx, P.u, P.v, P.cu, P.cv)
        ic, jc = g.cell_of(P.x, P.y)
        cell = ic * g.ny + jc
        stressed = self.solver.active[cell]
        self.particle_stressed = stressed
        cell_active = self.solver.active[:op.n_cells].reshape(g.nx, g.ny)
        # continuity on the particles with the divergence the momentum step solved for (stage 5b)
        self.particle_divergence = particle_divergence(P, ug, vg, cell_active, stressed, g.dx)
        nu_new = packing_after_step(P, self.particle_divergence, stressed, cell, self.nu[ic, jc], dt, mat)
        x_old, y_old = P.x.copy(), P.y.copy()
        P.x += dt * P.u
        P.y += dt * P.v
        P.nu[:] = nu_new
        # stage 6: particles that crossed an opening leave; the others are put back inside
        stay = self.outflow.remove(P, x_old, y_old)
        if not stay.all():
            self.particles = P = P.keep(stay)
            self.particle_divergence = self.particle_divergence[stay]
            self.particle_stressed = stressed[stay]
        clamp_particles(P.x, P.y, g, self.offsets)
        self._correct_spacing()

    def _correct_spacing(self):
        """Move the particles apart where their bulk volumes overlap (solids/spacing.py)."""
        g, P = self.grid, self.particles
        if not P.count:
            return
        rho = self.material.density

        def fill():
            *_, vc = particles_to_grid(P.x, P.y, P.u, P.v, P.cu, P.cv, P.mass, P.volume(rho),
                                       g.dx, g.nx, g.ny, -1.0, -1.0, self.outflow.fold_masks)
            return vc / g.cell_volume

        F = fill()
        if compact_loose(P, F, g.dx, self.material.nu_min, SPACING_TOLERANCE):
            F = fill()  # loose particles took what they could of the overlap by packing
        xc = (np.arange(g.nx) + 0.5) * g.dx
        yc = (np.arange(g.ny) + 0.5) * g.dx
        o = self.offsets
        blocked = ((xc < o["left"]) | (xc > g.length_x - o["right"]))[:, None] | \
                  ((yc < o["bottom"]) | (yc > g.length_y - o["top"]))[None, :]
        d = spacing_displacement(F, g.dx, SPACING_TOLERANCE, blocked)
        if d is None:
            return
        displace_particles(P, d[0], d[1], g.dx)
        clamp_particles(P.x, P.y, g, self.offsets)

    def _add_particles(self, new):
        """Append particles (from the feed), growing every per-particle array with them: a new
        particle has no divergence yet and its cell is taken stress-free."""
        if not new.count:
            return
        self.particles = self.particles.append(new)
        self.particle_divergence = np.concatenate([self.particle_divergence, np.zeros(new.count)])
        if getattr(self, "particle_stressed", None) is not None:
            self.particle_stressed = np.concatenate([self.particle_stressed, np.zeros(new.count, bool)])

    def _record_forces(self, react):
        """Each wall's force on the material (N/m): the reactions of the faces it acts on (those it
        prescribes, interior ones too once it has moved inwards, and a friction wall's tangential
        faces), plus, for a no-slip or moving wall, the tangential force through its ghost
        velocities, read by virtual power."""
        g, n_u = self.grid, self.op.n_u
        Ru = react[:n_u].reshape(g.nx + 1, g.ny)
        Rv = react[n_u:].reshape(g.nx, g.ny + 1)
        self.reaction_u, self.reaction_v = Ru, Rv
        own_u, own_v = face_walls(g, self.scene.boundaries, self.offsets)
        self.wall_force = {}
        for k, s in enumerate(SIDES):
            shear = self.solver.wall_shear(self.unit_wall_terms[s])
            fx, fy = float(Ru[own_u == k].sum()), float(Rv[own_v == k].sum())
            self.wall_force[s] = (fx, fy + shear) if s in ("left", "right") else (fx + shear, fy)

    # --- the Model contract ------------------------------------------------------------------
    def cell_pressure(self):
        """Pressure p = -(sxx + syy + szz)/3 at cell centres (Pa, compression positive), (nx, ny)."""
        sxx, syy, szz, _ = self.cell_stress()
        return -(sxx + syy + szz) / 3.0

    def cell_stress(self):
        """Stress at cell centres (Pa, tension positive): sxx, syy, szz, sxy, each (nx, ny)."""
        n = self.op.n_cells
        lam = self.solver.lam[:n]
        shape = (self.grid.nx, self.grid.ny)
        return tuple(lam[:, k].reshape(shape) for k in range(4))

    def diagnostics(self) -> dict:
        P = self.particles
        speed = np.sqrt(P.u ** 2 + P.v ** 2)
        d = {
            "solids_mass": float(P.mass.sum()),
            "kinetic_energy": float(0.5 * (P.mass * speed ** 2).sum()),
            "max_speed": float(speed.max()) if P.count else 0.0,
            "max_nu": float(P.nu.max()) if P.count else 0.0,
            "max_mass_fraction": float(self.mass_fraction.max()) if P.count else 0.0,  # solids volume per cell volume
            "particles": float(P.count),
        }
        for s in SIDES:
            fx, fy = self.wall_force[s]
            d[f"force_x_{s}"] = fx
            d[f"force_y_{s}"] = fy
        rate = getattr(self, "momentum_rate", (0.0, 0.0))
        d["momentum_rate_x"], d["momentum_rate_y"] = rate
        return d

    def fields(self) -> dict:
        sxx, syy, szz, sxy = self.cell_stress()
        p = self.cell_pressure()
        out = {
            "nu": Field(self.nu, "cell", ""),
            "mass_fraction": Field(self.mass_fraction, "cell", ""),
            "pressure": Field(p, "cell", "Pa"),
            "stress_xx": Field(sxx, "cell", "Pa"),
            "stress_yy": Field(syy, "cell", "Pa"),
            "stress_zz": Field(szz, "cell", "Pa"),
            "stress_xy": Field(sxy, "cell", "Pa"),
        }
        if hasattr(self, "grid_u"):
            out["u"] = Field(self.grid_u, "u", "m/s")
            out["v"] = Field(self.grid_v, "v", "m/s")
        return out

    def check(self):
        P = self.particles
        for name in ("x", "y", "u", "v", "nu"):
            a = getattr(P, name)
            if not np.isfinite(a).all():
                k = int(np.flatnonzero(~np.isfinite(a))[0])
                return f"non-finite particle {name} at t={self.time:.6g} s (particle {k}): the step diverged"
        if P.count and P.nu.max() >= self.material.nu_max:
            k = int(P.nu.argmax())
            return (f"nu = {P.nu[k]:.6f} >= nu_max at x={P.x[k]:.4g} m, y={P.y[k]:.4g} m, t={self.time:.6g} s: "
                    "compaction faster than the step resolves")
        return None

    def get_state(self) -> dict:
        st = {f"particles/{k}": v for k, v in self.particles.as_dict().items()}
        st["particle_divergence"] = self.particle_divergence.copy()
        if getattr(self, "particle_stressed", None) is not None:
            st["particle_stressed"] = self.particle_stressed.astype(np.uint8)
        st["stress"] = self.solver.lam.copy()
        st["gamma"] = self.solver.gamma.copy()
        st["envelope_parameter"] = self.solver.b_env.copy()
        st["penalty_factor"] = np.array(self.solver.r_factor)
        st["wall_traction"] = self.solver.lam_wall.copy()
        st["wall_slip"] = self.solver.gamma_wall.copy()
        if self.carried_velocity is not None:
            for name, a in zip(MEMORY_KEYS, self.carried_velocity):
                st[f"velocity_memory/{name}"] = np.array(a)
        st["offsets"] = np.array([self.offsets[s] for s in SIDES])
        st["time"] = np.array(self.time)
        st["step_count"] = np.array(self.step_count)
        st.update(self.outflow.get_state())
        if self.feed is not None:
            st.update(self.feed.get_state())
        return st

    def set_state(self, st) -> None:
        self.particles = Particles.from_dict({k.split("/", 1)[1]: v for k, v in st.items() if k.startswith("particles/")})
        self.solver.lam = np.array(st["stress"], dtype=np.float64)
        self.solver.gamma = np.array(st["gamma"], dtype=np.float64)
        if "envelope_parameter" in st:
            self.solver.b_env = np.array(st["envelope_parameter"], dtype=np.float64)
        if "penalty_factor" in st:
            self.solver.r_factor = float(st["penalty_factor"])
            self.solver.lam_wall = np.array(st["wall_traction"], dtype=np.float64)
            self.solver.gamma_wall = np.array(st["wall_slip"], dtype=np.float64)
        self.carried_velocity = None
        if f"velocity_memory/{MEMORY_KEYS[0]}" in st:
            u, v, hu, hv, dt = (np.array(st[f"velocity_memory/{k}"]) for k in MEMORY_KEYS)
            self.carried_velocity = (u.astype(np.float64), v.astype(np.float64), hu.astype(bool), hv.astype(bool),
                                    float(dt))
        self.offsets = {s: float(v) for s, v in zip(SIDES, st["offsets"])}
        self.time = float(st["time"])
        self.step_count = int(st["step_count"])
        self.outflow.set_state(st)
        if self.feed is not None:
            self.feed.set_state(st)
        self._grid_state()
        self.particle_divergence = np.array(st["particle_divergence"], dtype=np.float64)
        if "particle_stressed" in st:
            self.particle_stressed = np.array(st["particle_stressed"], dtype=bool)
