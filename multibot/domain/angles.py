"""Angles: the one wrap helper for headings and heading errors."""

from __future__ import annotations

import math


def wrap_angle(angle: float) -> float:
    """``angle`` [rad] wrapped to (-pi, pi]."""
    return math.atan2(math.sin(angle), math.cos(angle))
