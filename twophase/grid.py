"""The uniform two-dimensional staggered (MAC) grid.

A rectangle [x0, x0 + nx*dx] x [y0, y0 + ny*dx] is cut into nx x ny square cells of side dx (m).
Quantities live at four kinds of place (Harlow & Welch 1965, the marker-and-cell layout):

====== ======================= ============== =========================================
name   where                   array shape    typical content
====== ======================= ============== =========================================
cell   cell centres            (nx, ny)       volume fraction, pressure, normal stress
u      vertical faces          (nx + 1, ny)   x-velocity
v      horizontal faces        (nx, ny + 1)   y-velocity
node   cell corners            (nx + 1, ny+1) shear strain rate and shear stress
====== ======================= ============== =========================================

Every array is indexed ``[i, j]`` with ``i`` counting along x and ``j`` along y, so ``a[i, j]`` of a
cell array is the cell whose centre is at ``(x0 + (i + 1/2) dx, y0 + (j + 1/2) dx)``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LOCATIONS = ("cell", "u", "v", "node")


@dataclass(frozen=True)
class StaggeredGrid:
    """A uniform MAC grid of ``nx`` x ``ny`` square cells of side ``dx`` (m), corner at (x0, y0)."""

    nx: int
    ny: int
    dx: float
    x0: float = 0.0
    y0: float = 0.0

    def __post_init__(self):
        if int(self.nx) != self.nx or self.nx < 1:
            raise ValueError(f"grid nx must be a positive integer, got {self.nx}")
        if int(self.ny) != self.ny or self.ny < 1:
            raise ValueError(f"grid ny must be a positive integer, got {self.ny}")
        if not (np.isfinite(self.dx) and self.dx > 0):
            raise ValueError(f"grid dx must be a positive length in m, got {self.dx}")

    # --- sizes -----------------------------------------------------------------------------
    @property
    def length_x(self) -> float:
        """Domain length along x (m)."""
        return self.nx * self.dx

    @property
    def length_y(self) -> float:
        """Domain height along y (m)."""
        return self.ny * self.dx

    @property
    def cell_volume(self) -> float:
        """Area of one cell (m^2); a volume per unit depth in plane strain."""
        return self.dx * self.dx

    def shape(self, location: str) -> tuple[int, int]:
        """Array shape of a field stored at ``location`` (one of LOCATIONS)."""
        nx, ny = self.nx, self.ny
        shapes = {"cell": (nx, ny), "u": (nx + 1, ny), "v": (nx, ny + 1), "node": (nx + 1, ny + 1)}
        try:
            return shapes[location]
        except KeyError:
            raise ValueError(f"unknown grid location {location!r}; valid: {', '.join(LOCATIONS)}") from None

    def zeros(self, location: str, dtype=np.float64) -> np.ndarray:
        """A zero field at ``location``."""
        return np.zeros(self.shape(location), dtype=dtype)

    # --- coordinates -----------------------------------------------------------------------
    @property
    def x_centres(self) -> np.ndarray:
        """x of cell centres, shape (nx,) (m)."""
        return self.x0 + (np.arange(self.nx) + 0.5) * self.dx

    @property
    def y_centres(self) -> np.ndarray:
        """y of cell centres, shape (ny,) (m)."""
        return self.y0 + (np.arange(self.ny) + 0.5) * self.dx

    @property
    def x_faces(self) -> np.ndarray:
        """x of vertical faces and nodes, shape (nx + 1,) (m)."""
        return self.x0 + np.arange(self.nx + 1) * self.dx

    @property
    def y_faces(self) -> np.ndarray:
        """y of horizontal faces and nodes, shape (ny + 1,) (m)."""
        return self.y0 + np.arange(self.ny + 1) * self.dx

    def axes(self, location: str) -> tuple[np.ndarray, np.ndarray]:
        """The 1-D x and y coordinates (m) of the points of ``location``."""
        self.shape(location)
        x = self.x_faces if location in ("u", "node") else self.x_centres
        y = self.y_faces if location in ("v", "node") else self.y_centres
        return x, y

    def coordinates(self, location: str) -> tuple[np.ndarray, np.ndarray]:
        """2-D arrays X, Y (m) of the points of ``location``, indexed [i, j]."""
        x, y = self.axes(location)
        return np.meshgrid(x, y, indexing="ij")

    # --- index helpers ---------------------------------------------------------------------
    def cell_of(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """Indices (i, j) of the cells containing the points (x, y), clipped to the grid."""
        i = np.clip(np.floor((np.asarray(x) - self.x0) / self.dx).astype(np.int64), 0, self.nx - 1)
        j = np.clip(np.floor((np.asarray(y) - self.y0) / self.dx).astype(np.int64), 0, self.ny - 1)
        return i, j

    def contains(self, x, y) -> np.ndarray:
        """True where the point (x, y) lies inside the closed domain rectangle."""
        x = np.asarray(x)
        y = np.asarray(y)
        return (x >= self.x0) & (x <= self.x0 + self.length_x) & (y >= self.y0) & (y <= self.y0 + self.length_y)

    @classmethod
    def from_extent(cls, length_x: float, length_y: float, dx: float, x0: float = 0.0, y0: float = 0.0):
        """The grid covering a length_x x length_y (m) rectangle with cells of side dx (m).

        Raises ValueError when the lengths are not whole multiples of dx (to 1e-9 relative).
        """
        if not (dx > 0):
            raise ValueError(f"dx must be positive (m), got {dx}")
        nx, ny = length_x / dx, length_y / dx
        for name, n in (("length_x", nx), ("length_y", ny)):
            if n < 1 - 1e-9 or abs(n - round(n)) > 1e-9 * max(1.0, n):
                raise ValueError(f"domain {name} must be a whole multiple of dx={dx} m (got {n:.6g} cells)")
        return cls(int(round(nx)), int(round(ny)), float(dx), float(x0), float(y0))
