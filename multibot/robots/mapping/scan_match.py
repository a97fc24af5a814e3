"""Correlative scan matching against a likelihood field (Olson, "Real-time correlative scan
matching", ICRA 2009; likelihood field: Thrun et al., *Probabilistic Robotics*, §6.4).

The map's occupied cells are turned into a field ``exp(-d^2 / 2 sigma^2)`` of the distance ``d``
to the nearest mapped surface point. A scan's end points, placed at a candidate pose, score the sum
of the field
under them. The search is exhaustive over a small window around the odometry's prediction,
coarse then fine, all candidates of one heading evaluated at once with numpy. This corrects the
wheel odometry's drift, the role scan matching plays inside Gmapping.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from multibot.robots.interface import Pose
from multibot.robots.mapping.grid import GridGeometry


@dataclass(frozen=True)
class MatchConfig:
    sigma: float = 0.12  # [m] width of the likelihood field
    window_xy: float = 0.1  # [m] half-width of the translation search (drift between scans
    # at 5 Hz is millimetres; the window also absorbs a few missed corrections)
    window_yaw: float = 0.03  # [rad] half-width of the heading search
    coarse_xy: float = 0.05  # [m] coarse translation step
    coarse_yaw: float = 0.015  # [rad] coarse heading step
    fine_xy: float = 0.0125  # [m]
    fine_yaw: float = 0.005  # [rad]
    prior_weight: float = 0.5  # score penalty per metre of correction (keeps ties at odometry)
    min_points: int = 20  # fewer scan points than this: no correction
    min_score: float = 0.35  # mean field value below which a match is distrusted


@dataclass(frozen=True)
class MatchResult:
    pose: Pose
    score: float  # mean likelihood of the end points, in [0, 1]
    accepted: bool


def distance_to(mask: np.ndarray) -> np.ndarray:
    """Exact Euclidean distance [cells] from every cell to the nearest True cell (OpenCV's
    ``distanceTransform``, DIST_MASK_PRECISE: Felzenszwalb & Huttenlocher's algorithm)."""
    return cv2.distanceTransform((~mask).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)


class LikelihoodField:
    """``exp(-d^2/2sigma^2)`` of the distance ``d`` from a point to the nearest mapped surface.

    For every cell the nearest occupied cell is found once per map version (OpenCV's
    ``distanceTransformWithLabels``, one label per occupied pixel, labels in raster order); a
    point then scores against that cell's mean return position, so the field is continuous and
    unbiased by the grid's quantisation.
    """

    def __init__(self, geometry: GridGeometry, sigma: float) -> None:
        self.geometry = geometry
        self.sigma = sigma
        self.near_x = np.full(geometry.shape, np.inf, np.float64)
        self.near_y = np.full(geometry.shape, np.inf, np.float64)
        self.version = -1

    def update(self, occupied: np.ndarray, version: int,
               hit_means: tuple[np.ndarray, np.ndarray] | None = None) -> None:
        if version == self.version:
            return
        self.version = version
        g = self.geometry
        if not occupied.any():
            self.near_x.fill(np.inf)
            self.near_y.fill(np.inf)
            return
        if hit_means is None:
            rows, cols = np.divmod(np.arange(g.nx * g.ny), g.nx)
            hit_means = (g.x0 + (cols + 0.5) * g.resolution, g.y0 + (rows + 0.5) * g.resolution)
        _, labels = cv2.distanceTransformWithLabels((~occupied).astype(np.uint8), cv2.DIST_L2,
                                                    cv2.DIST_MASK_5,
                                                    labelType=cv2.DIST_LABEL_PIXEL)
        occ_flat = np.flatnonzero(occupied.ravel())
        nearest = occ_flat[np.clip(labels.ravel() - 1, 0, occ_flat.size - 1)]
        self.near_x = hit_means[0][nearest].reshape(g.shape)
        self.near_y = hit_means[1][nearest].reshape(g.shape)

    def score(self, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """Sum of the field at points ``(..., P)`` -> ``(...)``; outside the grid scores 0."""
        g = self.geometry
        rows = np.floor((ys - g.y0) / g.resolution).astype(np.intp)
        cols = np.floor((xs - g.x0) / g.resolution).astype(np.intp)
        ok = (rows >= 0) & (rows < g.ny) & (cols >= 0) & (cols < g.nx)
        rows, cols = np.where(ok, rows, 0), np.where(ok, cols, 0)
        dx = xs - self.near_x[rows, cols]
        dy = ys - self.near_y[rows, cols]
        vals = np.exp(-(dx * dx + dy * dy) / (2 * self.sigma**2))
        return np.where(ok, vals, 0.0).sum(axis=-1)


def _search(field: LikelihoodField, bx: np.ndarray, by: np.ndarray, pose: Pose,
            center: tuple[float, float, float], half_xy: float, step_xy: float,
            half_yaw: float, step_yaw: float, prior: float) -> tuple[float, float, float, float]:
    """Best (x, y, yaw, raw score) over a window around ``center``; all candidates at once."""
    cx, cy, cyaw = center
    offs = np.arange(-half_xy, half_xy + 1e-9, step_xy)
    dx, dy = np.meshgrid(offs, offs, indexing="ij")
    dx, dy = dx.ravel(), dy.ravel()  # (T,)
    yaws = cyaw + np.arange(-half_yaw, half_yaw + 1e-9, step_yaw)  # (Y,)
    c, s = np.cos(yaws)[:, None], np.sin(yaws)[:, None]
    wx = cx + c * bx[None, :] - s * by[None, :]  # (Y, P)
    wy = cy + s * bx[None, :] + c * by[None, :]
    raw = field.score(wx[:, None, :] + dx[None, :, None], wy[:, None, :] + dy[None, :, None])
    dist = np.hypot(cx + dx - pose.x, cy + dy - pose.y)[None, :]
    turn = np.abs(yaws - pose.yaw)[:, None]
    pen = raw - prior * (dist + 0.5 * turn) * bx.size  # (Y, T)
    k = np.unravel_index(int(np.argmax(pen)), pen.shape)
    return float(cx + dx[k[1]]), float(cy + dy[k[1]]), float(yaws[k[0]]), float(raw[k])


def match(field: LikelihoodField, angles: np.ndarray, ranges: np.ndarray, predicted: Pose,
          config: MatchConfig | None = None) -> MatchResult:
    """The pose near ``predicted`` at which the scan (body-frame ``angles``, ``ranges``) best
    fits the map, or ``predicted`` itself (not accepted) when the scan or the fit is too poor."""
    cfg = config or MatchConfig()
    if ranges.size < cfg.min_points:
        return MatchResult(predicted, 0.0, False)
    bx, by = np.cos(angles) * ranges, np.sin(angles) * ranges
    prior = cfg.prior_weight * 0.05
    x, y, yaw, _ = _search(field, bx, by, predicted, (predicted.x, predicted.y, predicted.yaw),
                           cfg.window_xy, cfg.coarse_xy, cfg.window_yaw, cfg.coarse_yaw, prior)
    x, y, yaw, raw = _search(field, bx, by, predicted, (x, y, yaw), cfg.coarse_xy / 2,
                             cfg.fine_xy, cfg.coarse_yaw / 2, cfg.fine_yaw, prior)
    score = raw / ranges.size
    if score < cfg.min_score:
        return MatchResult(predicted, score, False)
    return MatchResult(Pose(x, y, predicted.z, predicted.roll, predicted.pitch, yaw), score, True)
