"""Log-odds occupancy grid built from 2D LiDAR scans (Moravec & Elfes 1985; Thrun et al.,
*Probabilistic Robotics*, ch. 9, inverse sensor model).

Each scan's beams are traced through the grid (numpy, all beams at once): the cells a beam passes
are made more likely free, the cell it ends in more likely occupied. Max-range readings clear the
space they cross but mark nothing. Cells are indexed ``[row, col]`` = ``[iy, ix]``, row 0 at the
grid's south edge, so ``grid[iy, ix]`` covers ``x0 + ix*res .. x0 + (ix+1)*res``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from multibot.robots.interface import LaserScan, Pose


@dataclass(frozen=True)
class GridGeometry:
    """Where a grid lies in the arena frame."""

    x0: float  # [m] west edge
    y0: float  # [m] south edge
    resolution: float  # [m] side of a cell
    nx: int  # columns (east)
    ny: int  # rows (north)

    @classmethod
    def square(cls, half_extent: float, resolution: float) -> GridGeometry:
        """A grid covering ``[-half_extent, half_extent]^2`` [m]."""
        n = int(math.ceil(2 * half_extent / resolution))
        return cls(-n * resolution / 2, -n * resolution / 2, resolution, n, n)

    @property
    def shape(self) -> tuple[int, int]:
        return (self.ny, self.nx)

    def to_cell(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of the cell holding the point (may lie outside the grid)."""
        return (int(math.floor((y - self.y0) / self.resolution)),
                int(math.floor((x - self.x0) / self.resolution)))

    def to_cells(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (np.floor((y - self.y0) / self.resolution).astype(np.intp),
                np.floor((x - self.x0) / self.resolution).astype(np.intp))

    def center(self, row: int, col: int) -> tuple[float, float]:
        """Arena coordinates [m] of a cell's centre."""
        return (self.x0 + (col + 0.5) * self.resolution, self.y0 + (row + 0.5) * self.resolution)

    def inside(self, row: int, col: int) -> bool:
        return 0 <= row < self.ny and 0 <= col < self.nx


@dataclass(frozen=True)
class SensorModel:
    """Inverse sensor model in log-odds."""

    l_occ: float = 0.9  # added where a beam ends
    l_free: float = -0.4  # added where a beam passes
    l_min: float = -4.0  # clamp, so that a moved obstacle can be re-learned
    l_max: float = 4.0
    occ_threshold: float = 0.6  # log-odds above which a cell counts as occupied
    free_threshold: float = -0.4  # log-odds below which a cell counts as free
    max_free_range: float = 7.0  # [m] clear no further than this along a beam


def scan_points(scan: LaserScan, max_points: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Beam angles [rad] (body frame) and ranges [m] of the valid returns, optionally thinned."""
    r = np.asarray(scan.ranges, dtype=np.float64)
    a = scan.angle_min + scan.angle_increment * np.arange(r.size)
    ok = np.isfinite(r) & (r >= scan.range_min) & (r < scan.range_max)
    a, r = a[ok], r[ok]
    if max_points is not None and r.size > max_points:
        keep = np.linspace(0, r.size - 1, max_points).astype(np.intp)
        a, r = a[keep], r[keep]
    return a, r


class OccupancyGrid:
    """A log-odds occupancy grid (float32) with scan integration."""

    def __init__(self, geometry: GridGeometry, model: SensorModel | None = None) -> None:
        self.geometry = geometry
        self.model = model or SensorModel()
        self.logodds = np.zeros(geometry.shape, np.float32)
        # sub-cell position of the returns that fell in each cell (sum of x, y and their count),
        # so that scan matching aligns to where surfaces are, not to cell centres
        self.hit_sum = np.zeros((3, geometry.ny * geometry.nx), np.float64)
        rows, cols = np.divmod(np.arange(geometry.nx * geometry.ny), geometry.nx)
        self._mean_x = geometry.x0 + (cols + 0.5) * geometry.resolution
        self._mean_y = geometry.y0 + (rows + 0.5) * geometry.resolution
        self.version = 0  # bumps on every change, so that derived maps know when to rebuild

    # ------------------------------------------------------------------ views
    def occupied(self) -> np.ndarray:
        """Boolean ``(ny, nx)``: cells believed occupied."""
        return self.logodds > self.model.occ_threshold

    def known(self) -> np.ndarray:
        """Boolean ``(ny, nx)``: cells observed as either free or occupied."""
        lo, m = self.logodds, self.model
        return (lo > m.occ_threshold) | (lo < m.free_threshold)

    def probability(self) -> np.ndarray:
        """Occupancy probability in [0, 1] (0.5 = unknown), float32."""
        return (1.0 / (1.0 + np.exp(-self.logodds))).astype(np.float32)

    # ------------------------------------------------------------------ update
    def integrate(self, scan: LaserScan, pose: Pose) -> None:
        """Fold one scan, taken at ``pose`` (sensor = body frame), into the grid."""
        g, m = self.geometry, self.model
        r = np.asarray(scan.ranges, dtype=np.float64)
        a = scan.angle_min + scan.angle_increment * np.arange(r.size) + pose.yaw
        valid = ~np.isnan(r) & (r >= scan.range_min)
        free_valid = valid.copy()
        free_valid[1::2] = False  # every other beam clears free space (hits use all beams)
        hit = valid & np.isfinite(r) & (r < scan.range_max)
        free_len = np.where(hit, r, min(scan.range_max, m.max_free_range))
        free_len = np.minimum(free_len, m.max_free_range)[free_valid]
        av = a[free_valid]
        c, s = np.cos(av), np.sin(av)
        step = g.resolution * 0.8
        k = int(math.ceil(free_len.max() / step)) if free_len.size else 0
        flat = g.nx * g.ny
        free = np.zeros(flat, bool)
        if k > 0:
            d = np.arange(k) * step
            mask = d[None, :] < (free_len[:, None] - g.resolution * 0.7)
            px = pose.x + c[:, None] * d[None, :]
            py = pose.y + s[:, None] * d[None, :]
            rows, cols = g.to_cells(px[mask], py[mask])
            ok = (rows >= 0) & (rows < g.ny) & (cols >= 0) & (cols < g.nx)
            free[rows[ok] * g.nx + cols[ok]] = True
        occ = np.zeros(flat, bool)
        if hit.any():
            ah, rh = a[hit], r[hit]
            hx, hy = pose.x + np.cos(ah) * rh, pose.y + np.sin(ah) * rh
            rows, cols = g.to_cells(hx, hy)
            ok = (rows >= 0) & (rows < g.ny) & (cols >= 0) & (cols < g.nx)
            idx = rows[ok] * g.nx + cols[ok]
            occ[idx] = True
            np.add.at(self.hit_sum[0], idx, hx[ok])
            np.add.at(self.hit_sum[1], idx, hy[ok])
            np.add.at(self.hit_sum[2], idx, 1.0)
            cells = np.unique(idx)
            n = self.hit_sum[2, cells]
            self._mean_x[cells] = self.hit_sum[0, cells] / n
            self._mean_y[cells] = self.hit_sum[1, cells] / n
        free &= ~occ
        lo = self.logodds.reshape(-1)
        lo[free] = np.maximum(lo[free] + m.l_free, m.l_min)
        lo[occ] = np.minimum(lo[occ] + m.l_occ, m.l_max)
        self.version += 1

    def hit_means(self) -> tuple[np.ndarray, np.ndarray]:
        """Mean position [m] of the returns in each cell (flat); the cell centre where none."""
        return self._mean_x, self._mean_y

    def mark_occupied(self, mask: np.ndarray) -> None:
        """Set cells as surely occupied (e.g. the space outside the geofence)."""
        self.logodds[mask] = self.model.l_max
        self.version += 1
