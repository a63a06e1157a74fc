"""Walls of the solids domain: which face velocities are prescribed, ghost rules, Coulomb friction.

Each side of the rectangle is a wall (twophase.scene.Wall) of one kind:

- free-slip: zero normal velocity relative to the wall, zero shear stress (mirror ghosts);
- no-slip:   the material sticks: ghost = 2 U_wall - inside for the tangential component;
- friction:  Coulomb friction of angle delta: the tangential traction is at most tan(delta) times
             the normal compression, the material slips where it would exceed it
             (solids/momentum_solve.py holds the dissipation term); the shear rate at the wall
             itself is taken free-slip so that the friction term alone transmits traction.

A wall whose prescribed velocity has a normal component moves: it is a piston, its position the
integral of that velocity, and every face behind it (staircase at face resolution) takes its
velocity; particles that would pass it are put back on it. A tangential velocity moves a wall in
its own plane (a lid, a conveyor floor).
"""
from __future__ import annotations

import math

import numpy as np

SIDES = ("left", "right", "bottom", "top")
NORMAL_SIGN = {"left": 1.0, "right": -1.0, "bottom": 1.0, "top": -1.0}  # inward normal


def ghost_sign(kind: str) -> float:
    """s in ghost = s * inside + (1 - s) U for the tangential component at a wall."""
    return -1.0 if kind == "no-slip" else 1.0


def wall_velocities(boundaries, t):
    """{side: (normal velocity along the inward normal, tangential velocity)} at time t (m/s)."""
    out = {}
    for side in SIDES:
        vx, vy = boundaries.side(side).velocity_at(t)
        if side in ("left", "right"):
            out[side] = (NORMAL_SIGN[side] * vx, vy)
        else:
            out[side] = (NORMAL_SIGN[side] * vy, vx)
    return out


def _wall_rows(grid, side, d):
    """The faces wall `side`, moved inwards by d (m), prescribes: (normal, tangential) boolean masks
    along its axis — over u-face x (left/right) or v-face y (bottom/top) for the normal velocity, over
    the cell centres of the other component for the tangential one."""
    n_norm, dx = (grid.nx if side in ("left", "right") else grid.ny), grid.dx
    faces = np.arange(n_norm + 1) * dx
    centres = (np.arange(n_norm) + 0.5) * dx
    half = 0.5 * dx * (d > 0)
    if side in ("left", "bottom"):
        return faces <= d + half, centres < d
    length = n_norm * dx
    return faces >= length - d - half, centres > length - d


def prescribed_faces(grid, walls, offsets, velocities):
    """Boolean masks and values of the prescribed face velocities, for u and v faces.

    offsets: {side: distance (m) the wall has moved inwards}; velocities: from wall_velocities."""
    fix_u, val_u, fix_v, val_v, _, _ = _prescribe(grid, offsets, velocities)
    return fix_u, val_u, fix_v, val_v


def face_walls(grid, boundaries, offsets):
    """Which wall acts on each face: int arrays over u and v faces, the index in SIDES or -1. A wall
    owns the faces it prescribes (a corner face goes to the wall that prescribes it last, as its
    value does in prescribed_faces) and, if it is a friction wall, the tangential faces in front of
    it (friction_faces)."""
    zero = {side: (0.0, 0.0) for side in SIDES}
    own_u, own_v = _prescribe(grid, offsets, zero)[4:]
    for k, side in enumerate(SIDES):
        if boundaries.side(side).kind != "friction":
            continue
        first = first_free_cell(side, offsets.get(side, 0.0), grid)
        if side in ("left", "right"):
            rows = own_v[first, 1:-1]
        else:
            rows = own_u[1:-1, first]
        rows[rows < 0] = k
    return own_u, own_v


def _prescribe(grid, offsets, velocities):
    """prescribed_faces' masks and values, and which side set each face (face_walls)."""
    nx, ny = grid.nx, grid.ny
    fix_u = np.zeros((nx + 1, ny), bool)
    fix_v = np.zeros((nx, ny + 1), bool)
    val_u = np.zeros((nx + 1, ny))
    val_v = np.zeros((nx, ny + 1))
    own_u = np.full((nx + 1, ny), -1)
    own_v = np.full((nx, ny + 1), -1)
    for k, side in enumerate(SIDES):
        Un, Ut = velocities[side]
        m_norm, m_tan = _wall_rows(grid, side, offsets[side])
        sign = 1.0 if side in ("left", "bottom") else -1.0  # the normal velocity points inwards
        if side in ("left", "right"):
            norm = (fix_u, val_u, own_u, np.s_[m_norm, :])
            tan = (fix_v, val_v, own_v, np.s_[m_tan, :])
        else:
            norm = (fix_v, val_v, own_v, np.s_[:, m_norm])
            tan = (fix_u, val_u, own_u, np.s_[:, m_tan])
        for (fix, val, own, where), value in ((norm, sign * Un), (tan, Ut)):
            fix[where] = True
            val[where] = value
            own[where] = k
    return fix_u, val_u, fix_v, val_v, own_u, own_v


def clamp_particles(x, y, grid, offsets, eps_rel=1e-9):
    """Put particles that crossed a wall (or a piston) back onto it, in place."""
    eps = eps_rel * grid.dx
    lo_x, hi_x, lo_y, hi_y = wall_positions(grid, offsets)
    np.clip(x, lo_x + eps, hi_x - eps, out=x)
    np.clip(y, lo_y + eps, hi_y - eps, out=y)


def wall_positions(grid, offsets):
    """x of the left and right walls, y of the bottom and top walls (m), after they have moved
    ``offsets`` (m) inwards."""
    return (offsets["left"], grid.length_x - offsets["right"], offsets["bottom"], grid.length_y - offsets["top"])


def first_free_cell(side, offset, grid):
    """Index of the first cell column (left/right) or row (bottom/top) in front of a wall that has
    moved ``offset`` (m) inwards: the cells whose centre lies behind it are prescribed
    (prescribed_faces), so the wall's contact is with the next one."""
    n = grid.nx if side in ("left", "right") else grid.ny
    k = max(int(math.ceil(offset / grid.dx - 0.5 - 1e-12)), 0) if offset > 0 else 0
    k = min(k, n - 1)
    return k if side in ("left", "bottom") else n - 1 - k


def friction_faces(grid, boundaries, velocities, offsets=None):
    """Arrays describing the tangential faces next to friction walls (see WallFriction); a wall
    that has moved (offsets, m) acts on the first cells in front of it."""
    nx, ny, dx = grid.nx, grid.ny, grid.dx
    offsets = offsets or {}
    n_u = (nx + 1) * ny
    faces, length, U, point, comp, tand = [], [], [], [], [], []
    for side in SIDES:
        wall = boundaries.side(side)
        if wall.kind != "friction":
            continue
        t = math.tan(math.radians(wall.friction_deg))
        Ut = velocities[side][1]
        if side in ("left", "right"):
            i = first_free_cell(side, offsets.get(side, 0.0), grid)
            for j in range(1, ny):  # v faces v[i, j]; j = 0, ny are wall-normal faces
                faces.append(n_u + i * (ny + 1) + j)
                point.append(i * ny + min(j, ny - 1))
                comp.append(0)
                length.append(dx)
                U.append(Ut)
                tand.append(t)
        else:
            j = first_free_cell(side, offsets.get(side, 0.0), grid)
            for i in range(1, nx):
                faces.append(i * ny + j)
                point.append(min(i, nx - 1) * ny + j)
                comp.append(1)
                length.append(dx)
                U.append(Ut)
                tand.append(t)
    return (np.array(faces, dtype=np.int64), np.array(length), np.array(U), np.array(point, dtype=np.int64),
            np.array(comp, dtype=np.int64), np.array(tand))


# the tangential faces of the first row (column) of cells at each wall: component, row (column) index
_FIRST_TANGENTIAL = {"bottom": ("u", 0), "top": ("u", -1), "left": ("v", 0), "right": ("v", -1)}


def hold_unstressed_at_no_slip(u, v, cell_active, signs, velocities):
    """Stress-free material touching a no-slip wall moves with the wall (in place, faces u, v).

    For stressed material the no-slip condition enters the momentum solve through the ghost strain
    rate at the wall, and the material may still slip plastically in the first half cell. Material
    that carries no stress (nu <= nu_min: grains without a contact network) has no stress to resist
    that slip, so the ghost alone leaves it gliding along a rough wall: the creep of a heap's toe over
    its floor. Here the tangential faces of the first row (column) next to a no-slip wall, where
    neither adjacent cell carries stress, take the wall's tangential velocity: the grains stick to the
    wall they touch, as the grid nodes on a no-slip wall do in MPM (Sulsky et al. 1994).

    u: (nx+1, ny), v: (nx, ny+1) face velocities (m/s); cell_active: (nx, ny) bool, the cells that
    carry stress; signs: ghost signs per side (-1: no-slip); velocities: from wall_velocities.
    Empty faces are set too: the caller extends air faces from the material afterwards.
    """
    for side, (component, k) in _FIRST_TANGENTIAL.items():
        if signs[side] != -1.0:
            continue
        if component == "u":  # u[i, k], i = 1..nx-1, lies between cells (i-1, k) and (i, k)
            active, faces = cell_active[:, k], u[1:-1, k]
        else:
            active, faces = cell_active[k, :], v[k, 1:-1]
        faces[~(active[:-1] | active[1:])] = velocities[side][1]
