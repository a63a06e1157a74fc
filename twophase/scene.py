"""The scene: everything that defines a run, as validated, immutable objects. SI units throughout.

A scene names the phases it needs (``phases = ("solids",)``, ``("fluid",)`` or both); only those are
built. Each part checks its own values when it is made and raises :class:`InputError` naming the
parameter and its valid range, so a scene that exists is a scene that can run.

The physics packages read the scene; the scene knows nothing of them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from .errors import InputError, check_choice, check_range
from .grid import StaggeredGrid

PHASES = ("solids", "fluid")
#: Where a package registers the material class of its phase (pyproject.toml's entry points).
MATERIAL_ENTRY_POINTS = "twophase.materials"
_MATERIALS: dict[str, type] = {}
WALL_KINDS = ("free-slip", "no-slip", "friction", "inflow", "outflow", "periodic")
SIDES = ("left", "right", "bottom", "top")


def register_material(phase: str, cls: type) -> None:
    """Name the dataclass that describes the material of ``phase``; the physics package of that
    phase does so when it is imported."""
    _MATERIALS[check_choice("phase", phase, PHASES)] = cls


def material_class(phase: str) -> type:
    """The material class registered for ``phase``, looked up among the installed packages' entry
    points when no imported package has registered one."""
    if phase not in _MATERIALS:
        from importlib.metadata import entry_points
        for point in entry_points(group=MATERIAL_ENTRY_POINTS):
            if point.name == phase:
                register_material(phase, point.load())
    if phase not in _MATERIALS:
        raise InputError(f"no material class is registered for the {phase} phase: install (pip install -e .) "
                         f"or import the package that provides it")
    return _MATERIALS[phase]


@dataclass(frozen=True)
class Domain:
    """The rectangle [0, length_x] x [0, length_y] (m) meshed with square cells of side dx (m)."""

    length_x: float = 1.0
    length_y: float = 1.0
    dx: float = 0.05

    def __post_init__(self):
        check_range("domain.length_x", self.length_x, 0, None, lo_open=True, unit="m")
        check_range("domain.length_y", self.length_y, 0, None, lo_open=True, unit="m")
        check_range("domain.dx", self.dx, 0, min(self.length_x, self.length_y), lo_open=True, unit="m")
        try:
            self.grid()
        except ValueError as err:
            raise InputError(str(err)) from None

    def grid(self) -> StaggeredGrid:
        """The staggered grid of this domain."""
        return StaggeredGrid.from_extent(self.length_x, self.length_y, self.dx)


@dataclass(frozen=True)
class Wall:
    """One side of the domain.

    kind            free-slip | no-slip | friction (Coulomb, angle friction_deg) for the solids;
                    no-slip | free-slip | inflow | outflow (fixed pressure) | periodic for the fluid
    friction_deg    wall friction angle delta (degrees), 0 <= delta < 90, for kind = "friction"
    velocity        the wall's prescribed velocity history: rows (t s, v_x m/s, v_y m/s), linear in
                    between and held after the last row; empty means at rest. For the fluid's
                    inflow it is the inflow velocity; a moving lid is a no-slip wall with velocity.
    apertures       intervals (start m, end m) along the wall, measured from its lower/left end,
                    through which solids leave the domain (outflow)
    """

    kind: str = "free-slip"
    friction_deg: float = 0.0
    velocity: tuple = ()
    apertures: tuple = ()

    def __post_init__(self):
        check_choice("wall.kind", self.kind, WALL_KINDS)
        check_range("wall.friction_deg", self.friction_deg, 0, 90, hi_open=True, unit="deg")
        rows = tuple(tuple(float(v) for v in row) for row in self.velocity)
        if any(len(r) != 3 for r in rows):
            raise InputError("wall.velocity rows must be (t, v_x, v_y) triples (s, m/s, m/s)")
        if any(b[0] <= a[0] for a, b in zip(rows, rows[1:])):
            raise InputError("wall.velocity times must increase from row to row")
        object.__setattr__(self, "velocity", rows)
        gaps = tuple(tuple(float(v) for v in g) for g in self.apertures)
        if any(len(g) != 2 or not (g[1] > g[0]) for g in gaps):
            raise InputError("wall.apertures must be (start, end) pairs with end > start (m)")
        object.__setattr__(self, "apertures", gaps)

    def velocity_at(self, t: float) -> tuple[float, float]:
        """The prescribed wall velocity (m/s) at time t (s)."""
        rows = self.velocity
        if not rows:
            return (0.0, 0.0)
        if t <= rows[0][0]:
            return rows[0][1], rows[0][2]
        for a, b in zip(rows, rows[1:]):
            if t <= b[0]:
                w = (t - a[0]) / (b[0] - a[0])
                return a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2])
        return rows[-1][1], rows[-1][2]


@dataclass(frozen=True)
class Boundaries:
    """The four sides of the rectangular domain."""

    left: Wall = field(default_factory=Wall)
    right: Wall = field(default_factory=Wall)
    bottom: Wall = field(default_factory=Wall)
    top: Wall = field(default_factory=Wall)

    def __post_init__(self):
        for a, b in (("left", "right"), ("bottom", "top")):
            pa, pb = getattr(self, a).kind == "periodic", getattr(self, b).kind == "periodic"
            if pa != pb:
                raise InputError(f"boundaries.{a} and boundaries.{b} must both be periodic or neither")

    def side(self, name: str) -> Wall:
        return getattr(self, check_choice("side", name, SIDES))


@dataclass(frozen=True)
class Block:
    """A rectangle [x0, x1] x [y0, y1] (m) initially filled with solids at fraction nu, moving at
    velocity (v_x, v_y) (m/s)."""

    x0: float = 0.0
    x1: float = 1.0
    y0: float = 0.0
    y1: float = 1.0
    nu: float = 0.55
    velocity: tuple = (0.0, 0.0)

    def __post_init__(self):
        if not (self.x1 > self.x0 and self.y1 > self.y0):
            raise InputError(f"block must have x1 > x0 and y1 > y0, got x: {self.x0}..{self.x1}, y: {self.y0}..{self.y1}")
        check_range("block.nu", self.nu, 0, 1, lo_open=True, hi_open=True)
        vel = tuple(float(v) for v in self.velocity)
        if len(vel) != 2:
            raise InputError("block.velocity must be (v_x, v_y) in m/s")
        object.__setattr__(self, "velocity", vel)


@dataclass(frozen=True)
class TimeControl:
    """end_time (s); dt (s) the largest step, or 0 for the model's stable step alone (a step is never
    longer than the model's stable step, limited by cfl); output_interval (s)
    between outputs; checkpoint_interval (s), 0 for none; seed of any random choice."""

    end_time: float = 1.0
    dt: float = 0.0
    cfl: float = 0.5
    output_interval: float = 0.1
    checkpoint_interval: float = 0.0
    seed: int = 0

    def __post_init__(self):
        check_range("time.end_time", self.end_time, 0, None, lo_open=True, unit="s")
        check_range("time.dt", self.dt, 0, self.end_time, unit="s")
        check_range("time.cfl", self.cfl, 0, 1, lo_open=True)
        check_range("time.output_interval", self.output_interval, 0, None, lo_open=True, unit="s")
        check_range("time.checkpoint_interval", self.checkpoint_interval, 0, None, unit="s")
        if int(self.seed) != self.seed or self.seed < 0:
            raise InputError(f"time.seed must be a non-negative integer, got {self.seed!r}")


@dataclass(frozen=True)
class Scene:
    """A complete run description.

    phases              the phases to build, a subset of ("solids", "fluid")
    gravity             (g_x, g_y) in m/s^2
    solids, fluid       the materials of the phases named (None for a phase not present), each of the
                        class its phase's package registers (register_material)
    blocks              initial solids regions
    particles_per_cell  solids particles seeded per cell side (k gives k x k per cell)
    """

    name: str = "scene"
    phases: tuple = ("solids",)
    domain: Domain = field(default_factory=Domain)
    gravity: tuple = (0.0, -9.81)
    solids: object | None = None
    fluid: object | None = None
    boundaries: Boundaries = field(default_factory=Boundaries)
    blocks: tuple[Block, ...] = ()
    particles_per_cell: int = 2
    time: TimeControl = field(default_factory=TimeControl)

    def __post_init__(self):
        phases = tuple(self.phases)
        if not phases:
            raise InputError(f"phases must name at least one of {', '.join(PHASES)}")
        for p in phases:
            check_choice("phases", p, PHASES)
        if len(set(phases)) != len(phases):
            raise InputError(f"phases lists a phase twice: {phases}")
        object.__setattr__(self, "phases", phases)
        g = tuple(float(v) for v in self.gravity)
        if len(g) != 2 or not all(math.isfinite(v) for v in g):
            raise InputError(f"gravity must be (g_x, g_y) in m/s^2, got {self.gravity!r}")
        object.__setattr__(self, "gravity", g)
        for p in PHASES:
            material = getattr(self, p)
            if p in phases and material is None:
                raise InputError(f"phases names {p} but the scene has no [{p}] material")
            if material is not None and not isinstance(material, material_class(p)):
                raise InputError(f"the {p} material must be a {material_class(p).__name__}, got {material!r}")
        object.__setattr__(self, "blocks", tuple(self.blocks))
        if int(self.particles_per_cell) != self.particles_per_cell or not 1 <= self.particles_per_cell <= 6:
            raise InputError(f"particles_per_cell = {self.particles_per_cell!r} is out of range: valid 1..6 (per cell side)")

    def has(self, phase: str) -> bool:
        """True when the scene names ``phase``."""
        return phase in self.phases

    def grid(self) -> StaggeredGrid:
        return self.domain.grid()
