"""Artificial potential field for local obstacle avoidance (Khatib, "Real-time obstacle avoidance
for manipulators and mobile robots", IJRR 1986), as the local half of Theta*-APF (Zhang et al.,
paper ref. 22): Theta* gives the global path, the field bends the heading around what the LiDAR
sees close by.

The attractive force pulls towards a look-ahead point on the path (unit magnitude); each LiDAR
return within ``influence`` of the robot's hull pushes with Khatib's
``k (1/d - 1/d0) / d^2`` along the away direction. All in the body frame, numpy over all beams.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ApfConfig:
    influence: float = 0.45  # [m] d0: returns farther than this from the hull do not push
    gain: float = 0.02  # k of the repulsive term
    max_push: float = 1.5  # cap of the repulsive magnitude (relative to the unit attraction)


def apf_heading(target_body: tuple[float, float], points_body: np.ndarray, hull_radius: float,
                config: ApfConfig | None = None) -> tuple[float, float]:
    """Desired heading [rad] (body frame) and the repulsion's magnitude, for a robot at the
    origin heading +x, a target ``(x, y)`` [m] and obstacle points ``(n, 2)`` [m]."""
    cfg = config or ApfConfig()
    tx, ty = target_body
    norm = math.hypot(tx, ty)
    fx, fy = (tx / norm, ty / norm) if norm > 1e-9 else (0.0, 0.0)
    push = 0.0
    if points_body.size:
        r = np.hypot(points_body[:, 0], points_body[:, 1])
        d = np.maximum(r - hull_radius, 0.02)
        near = d < cfg.influence
        if near.any():
            dn, pn, rn = d[near], points_body[near], r[near]
            mag = cfg.gain * (1.0 / dn - 1.0 / cfg.influence) / (dn * dn)
            rx = -(mag * pn[:, 0] / rn).sum()
            ry = -(mag * pn[:, 1] / rn).sum()
            push = math.hypot(rx, ry)
            if push > cfg.max_push:
                rx, ry = rx * cfg.max_push / push, ry * cfg.max_push / push
                push = cfg.max_push
            fx, fy = fx + rx, fy + ry
    return math.atan2(fy, fx), push
