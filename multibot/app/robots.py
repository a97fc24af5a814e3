"""Robot backends by name, and the one function that opens a team of named robots for a site.

A backend is a class (or function) ``factory(world, *, seed, realtime_factor)`` returning a
:class:`~multibot.robots.interface.RobotBackend` (``.team``, ``.truth()``, ``.start()``,
``.close()``). Backends are registered in ``ROBOT_BACKENDS`` as ``"module:attribute"`` strings,
imported only when opened, so that a backend's dependencies (the simulator, ROS 2, MAVLink) stay
off the import path of everything that does not use it. Adding a backend is one line there.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import TYPE_CHECKING

from multibot.domain.errors import ConfigError
from multibot.robots.interface import RobotBackend

if TYPE_CHECKING:
    from multibot.sim.world import WorldSpec

DEFAULT_ROBOTS = "sim"
ROBOT_BACKENDS: dict[str, str] = {
    "sim": "multibot.sim.backend:SimRobots",
    "ros2": "multibot.ros.backend:open_ros2",  # UGV + cameras over ROS 2, UAV over MAVLink
}


def robot_backend_names() -> list[str]:
    return sorted(ROBOT_BACKENDS)


def robot_backend(name: str) -> Callable[..., RobotBackend]:
    """The factory registered under ``name``; ``ConfigError`` naming the known ones if none."""
    target = ROBOT_BACKENDS.get(name)
    if target is None:
        raise ConfigError(f"unknown robot backend {name!r}; registered: "
                          f"{', '.join(robot_backend_names())}")
    module, _, attribute = target.partition(":")
    factory: Callable[..., RobotBackend] = getattr(importlib.import_module(module), attribute)
    return factory


def open_robots(name: str, world: WorldSpec, *, seed: int = 0,
                realtime_factor: float | None = None) -> RobotBackend:
    """The robots of backend ``name`` for the site ``world``: the team the robot layer drives.

    ``seed`` seeds a simulated world; ``realtime_factor`` paces a simulator that is stepped by
    the robot layer's clock (``start`` runs it on its own instead). Raises ``ConfigError`` for an
    unknown backend name.
    """
    return robot_backend(name)(world, seed=seed, realtime_factor=realtime_factor)
