"""A particle source: solids poured through a narrow inlet at a prescribed mass rate.

The inlet is the horizontal segment [x_c - w/2, x_c + w/2] at height y_f (m). From t = 0 to the
feed time T it delivers the mass rate Q (kg/s per m of depth) as a stream of bulk solids fraction

    nu_f = Q / (rho_s V w),

moving down at the speed V (m/s): the stream that crosses the inlet in dt carries rho_s nu_f V w dt
= Q dt. The stream is discretised as rows of n = round(w / h) particles (h = dx / particles per cell
side, the lattice spacing of solids/particles.seed_block), each of mass m_p = rho_s nu_f (w/n) h,
so that a row carries M_row = Q h / V. Row k (k = 0, 1, ...) crosses the inlet at t_k = (k + 1)
M_row / Q and exists only if t_k <= T: by the time t the feed has delivered floor(Q min(t, T) /
M_row) rows, within one row of Q min(t, T). A row is inserted at the end of the step in which its
t_k falls, where a body leaving the inlet at t_k would be by then, in free fall:

    y = y_f - V (t - t_k) - g (t - t_k)^2 / 2,      v = -V - g (t - t_k).

A heap that grows up to the inlet chokes it: once material that carries stress (material at rest
or in frictional flow, not the stream) lies within one lattice row of the inlet under its opening,
the feed stops for good (Feed.choke), as a funnel stops when its cone reaches the outlet. Without
this the feed would go on inserting rows inside the heap.

A rising inlet (rise_clearance > 0, as a funnel lifted while the cone grows) instead moves up
whenever the stressed material under its opening comes closer than rise_clearance: the inlet is then
held rise_clearance above that material, so the stream always falls about that far onto the heap.
It rises at most to max_height (the domain's top less a cell); beyond that it chokes as above.

The feed is the only place particles are created. fed_mass is the sum of the masses of every
particle inserted, so that at every time the mass inside equals the initial mass plus fed_mass to
round-off (fewer only where an outflow boundary has removed some). Its state (rows delivered and
fed_mass, the inlet height, and the time it stopped if it was choked) is part of the model's restart state.
"""
from __future__ import annotations

import math

import numpy as np

from twophase.errors import InputError, check_range

from .particles import Particles


class Feed:
    """Inlet of width ``width`` (m) centred at ``x_centre`` (m) at height ``height`` (m), delivering
    ``rate`` (kg/s per m) downward at ``speed`` (m/s) from t = 0 to ``end_time`` (s); ``density``
    rho_s (kg/m^3), ``spacing`` h (m), ``gravity`` |g| (m/s^2), ``nu_max`` the maximum packing
    (the stream's nu_f must stay below it)."""

    def __init__(self, rate, x_centre, width, height, speed, end_time, density, spacing, gravity, nu_max,
                 rise_clearance=0.0, max_height=math.inf):
        check_range("feed_rate", rate, 0, None, lo_open=True, unit="kg/s per m")
        check_range("feed_width", width, 0, None, lo_open=True, unit="m")
        check_range("feed_speed", speed, 0, None, lo_open=True, unit="m/s")
        check_range("feed_time", end_time, 0, None, unit="s")
        check_range("spacing", spacing, 0, None, lo_open=True, unit="m")
        self.rate, self.x_centre, self.width, self.height = float(rate), float(x_centre), float(width), float(height)
        self.speed, self.end_time, self.gravity = float(speed), float(end_time), float(gravity)
        self.nu = self.rate / (density * self.speed * self.width)
        if not self.nu < nu_max:
            raise InputError(f"feed_rate = {rate:g} kg/s per m gives a stream of solids fraction nu_f = Q/(rho_s V w) = "
                             f"{self.nu:.3g} at feed_speed {speed:g} m/s through feed_width {width:g} m; it must stay "
                             f"below nu_max = {nu_max}: valid feed_rate < {nu_max * density * speed * width:.4g} kg/s per m")
        self.n_across = max(int(round(self.width / spacing)), 1)
        self.hx = self.width / self.n_across
        self.h = float(spacing)
        if 0.0 < rise_clearance <= self.h or rise_clearance < 0.0:
            raise InputError(f"feed_clearance = {rise_clearance} m: a rising inlet must stay more than one lattice row "
                             f"(h = {self.h:g} m) above the heap, or it chokes at once: valid feed_clearance = 0 "
                             f"(a fixed inlet) or feed_clearance > {self.h:g} m")
        self.rise_clearance, self.max_height = float(rise_clearance), float(max_height)
        self.particle_mass = density * self.nu * self.hx * self.h
        self.row_mass = self.particle_mass * self.n_across
        self.period = self.row_mass / self.rate  # s between rows, = h / V
        self.total_rows = int(math.floor(self.end_time / self.period * (1 + 1e-12)))
        self.rows = 0  # rows delivered
        self.fed_mass = 0.0  # kg per m, the sum of the masses of the particles inserted
        self.choked_at = None  # s: the time the heap reached the inlet (None: not choked)

    def rows_due(self, t: float) -> int:
        """Rows whose inlet time t_k = (k + 1) period is at or before t (s), at most those of the feed time."""
        return min(int(math.floor(t / self.period * (1 + 1e-12))), self.total_rows)

    def insert(self, t: float) -> Particles:
        """The particles of the rows due by time t (s) not delivered yet; updates rows and fed_mass."""
        k = np.arange(self.rows, self.rows_due(t))
        if not len(k):
            return Particles.empty()
        age = t - (k + 1) * self.period  # s since each row crossed the inlet, >= 0
        x_row = self.x_centre - 0.5 * self.width + (np.arange(self.n_across) + 0.5) * self.hx
        x = np.tile(x_row, len(k))
        a = np.repeat(age, self.n_across)
        y = self.height - self.speed * a - 0.5 * self.gravity * a * a
        v = -self.speed - self.gravity * a
        n = x.size
        new = Particles(x, y, np.zeros(n), v, np.zeros((n, 2)), np.zeros((n, 2)),
                        np.full(n, self.particle_mass), np.full(n, self.nu))
        self.rows = int(k[-1]) + 1
        self.fed_mass += float(new.mass.sum())
        return new

    @property
    def stop_time(self) -> float:
        """The time (s) the feed stops: its end_time, or the time it was choked."""
        return self.end_time if self.choked_at is None else self.choked_at

    def stressed_top(self, x, y, stressed, margin=0.0):
        """The top (m) of the material that carries stress (particles at x, y (m) with ``stressed``
        true) under the opening widened by ``margin`` (m) each side: the highest y + h/2, the top
        of a particle's share. None where no such particle is there."""
        under = stressed & (np.abs(x - self.x_centre) <= 0.5 * self.width + margin)
        return float(y[under].max()) + 0.5 * self.h if under.any() else None

    def follow(self, x, y, stressed, t: float) -> None:
        """After a step ending at t (s): raise a rising inlet to rise_clearance above the stressed
        material under its opening (particles at x, y with ``stressed`` true), or choke the feed if
        that material has reached the inlet (or a rising inlet its max_height)."""
        if self.choked_at is not None or self.rows >= self.total_rows:
            return
        top = self.stressed_top(x, y, stressed)
        if top is None:
            return
        if self.rise_clearance > 0.0 and top + self.rise_clearance > self.height:
            self.height = min(top + self.rise_clearance, self.max_height)
        if top >= self.height - self.h:  # the stressed material lies within one row h of the inlet
            self.choke(t)

    def choke(self, t: float) -> None:
        """Stop the feed at time t (s) for good: no row due after the ones already delivered."""
        if self.choked_at is None and self.rows < self.total_rows:
            self.choked_at = float(t)
            self.total_rows = self.rows

    def get_state(self) -> dict:
        st = {"feed/rows": np.array(self.rows), "feed/fed_mass": np.array(self.fed_mass),
              "feed/height": np.array(self.height)}
        if self.choked_at is not None:
            st["feed/choked_at"] = np.array(self.choked_at)
        return st

    def set_state(self, st) -> None:
        self.rows = int(st["feed/rows"])
        self.fed_mass = float(st["feed/fed_mass"])
        if "feed/height" in st:
            self.height = float(st["feed/height"])
        if "feed/choked_at" in st:
            self.choked_at = float(st["feed/choked_at"])
            self.total_rows = self.rows
