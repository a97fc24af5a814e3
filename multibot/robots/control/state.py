"""The state a controller's ``step()`` reports."""

from __future__ import annotations

from enum import StrEnum


class NavState(StrEnum):
    RUNNING = "running"
    ARRIVED = "arrived"
    FAILED = "failed"
