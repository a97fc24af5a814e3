"""A 2D LiDAR: all beams against all boxes and the walls at once (vectorised slab method).

Ray-box intersection by the slab method (Kay & Kajiya, SIGGRAPH 1986; Williams et al., "An
efficient and robust ray-box intersection algorithm", JGT 2005): each beam is expressed in every
box's frame and clipped against the box's two slabs; the nearest positive entry is the range.
The walls are the inside of the arena square. Beams that hit nothing within ``range_max``
return ``inf``; returns are corrupted by Gaussian noise and quantised to millimetres.
The scan plane is at ``height`` above the floor: boxes lower than it are not seen. The other
robots are passed per scan as discs (their collision footprint) and intersected exactly.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from multibot.sim.world import WorldSpec

Disc = tuple[float, float, float]  # x, y, radius [m]


@dataclass(frozen=True)
class LidarParams:
    beams: int = 360
    range_min: float = 0.12  # [m]
    range_max: float = 10.0  # [m]
    noise: float = 0.01  # [m] 1 sigma
    rate: float = 10.0  # [Hz]
    height: float = 0.3  # [m] scan plane above the floor


class Lidar:
    """Precomputes the box geometry of a world; ``scan(x, y, yaw, rng)`` gives the ranges."""

    def __init__(self, world: WorldSpec, params: LidarParams | None = None) -> None:
        self.p = params or LidarParams()
        self.half = world.half
        boxes = [b for b in world.obstacles if b.height > self.p.height]
        self.bx = np.array([b.x for b in boxes], float)
        self.by = np.array([b.y for b in boxes], float)
        self.bc = np.cos([b.yaw for b in boxes])
        self.bs = np.sin([b.yaw for b in boxes])
        self.hw = np.array([b.w / 2 for b in boxes], float)
        self.hh = np.array([b.h / 2 for b in boxes], float)
        self.reach = np.array([b.radius for b in boxes], float) + self.p.range_max
        self.angle_increment = 2 * np.pi / self.p.beams
        self.angle_min = -np.pi
        self.angles = self.angle_min + np.arange(self.p.beams) * self.angle_increment

    def true_ranges(self, x: float, y: float, yaw: float,
                    others: Sequence[Disc] = ()) -> np.ndarray:
        """Noise-free ranges [m] (inf beyond ``range_max``) from a sensor at (x, y, yaw), with
        ``others`` (discs (x, y, radius) [m]: the other robots) in the scene too."""
        a = self.angles + yaw
        dx, dy = np.cos(a), np.sin(a)
        dx[dx == 0.0] = 1e-300  # no exact zeros: the slab divisions below stay finite
        dy[dy == 0.0] = 1e-300
        # walls: the arena is |x|, |y| < half; the exit distance of the square
        tx = (np.copysign(self.half, dx) - x) / dx
        ty = (np.copysign(self.half, dy) - y) / dy
        best = np.minimum(tx, ty)
        near = np.hypot(x - self.bx, y - self.by) < self.reach  # cull boxes out of range
        if near.any():
            best = np.minimum(best, _slab(x, y, dx, dy, self.bx[near], self.by[near],
                                          self.bc[near], self.bs[near], self.hw[near],
                                          self.hh[near]))
        for cx, cy, r in others:  # ray-circle: entry at t = b - sqrt(b^2 - |o - c|^2 + r^2)
            ox, oy = cx - x, cy - y
            if math.hypot(ox, oy) > r + self.p.range_max:
                continue
            b = dx * ox + dy * oy
            disc = b * b - (ox * ox + oy * oy - r * r)
            with np.errstate(invalid="ignore"):
                t = b - np.sqrt(disc)
            best = np.minimum(best, np.where((disc >= 0) & (b > 0), np.maximum(t, 0.0), np.inf))
        return np.where(best <= self.p.range_max, best, np.inf)

    def scan(self, x: float, y: float, yaw: float, rng: np.random.Generator,
             others: Sequence[Disc] = ()) -> np.ndarray:
        """Noisy ranges [m] as float32: Gaussian noise, clipped to ``range_min``, mm steps."""
        r = self.true_ranges(x, y, yaw, others)
        noisy = r + rng.normal(0.0, self.p.noise, r.shape)
        noisy = np.where(np.isfinite(r), np.clip(noisy, self.p.range_min, self.p.range_max), r)
        return np.round(noisy, 3).astype(np.float32)


def _slab(x: float, y: float, dx: np.ndarray, dy: np.ndarray, bx: np.ndarray, by: np.ndarray,
          bc: np.ndarray, bs: np.ndarray, hw: np.ndarray, hh: np.ndarray) -> np.ndarray:
    """Nearest entry distance [m] of each beam (direction ``dx``, ``dy``) from (x, y) into any
    of the boxes (centres ``bx``, ``by``, yaw cos/sin ``bc``, ``bs``, half sides ``hw``,
    ``hh``); inf where a beam enters none."""
    ox, oy = x - bx, y - by  # (m,)
    lox = bc * ox + bs * oy  # sensor in the box frames
    loy = -bs * ox + bc * oy
    with np.errstate(divide="ignore", invalid="ignore"):  # a beam along a box side
        inv_x = 1.0 / (np.outer(dx, bc) + np.outer(dy, bs))  # (n, m) beam dirs
        inv_y = 1.0 / (np.outer(dy, bc) - np.outer(dx, bs))
        t1x, t2x = (-hw - lox) * inv_x, (hw - lox) * inv_x
        t1y, t2y = (-hh - loy) * inv_y, (hh - loy) * inv_y
        t_near = np.maximum(np.minimum(t1x, t2x), np.minimum(t1y, t2y))
        t_far = np.minimum(np.maximum(t1x, t2x), np.maximum(t1y, t2y))
        t_hit = np.where((t_near <= t_far) & (t_far > 0), np.maximum(t_near, 0.0), np.inf)
    return t_hit.min(axis=1)
