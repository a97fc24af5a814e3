"""The ``ros2`` robot backend: the team behind the seam, talking ROS 2 (UGV, cameras, clock)
and MAVLink (UAV) to robots in other processes, here or (configured) on the robots themselves.

The shape every backend has (shared decision, COMMON.md): ``.team``, ``.truth()`` (None: a real
robot has no ground truth), ``.start(realtime_factor)`` (the robots keep their own pace; this
waits until they are all there) and ``.close()``.
"""

from __future__ import annotations

import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from multibot.domain.errors import RobotLostError
from multibot.domain.fleet import DEFAULT_FLEET, fleet_names
from multibot.robots.interface import Pose, RobotBackend, RobotTeam
from multibot.ros.config import Ros2Settings, UavSettings
from multibot.ros.node import RosClock, RosRuntime
from multibot.ros.uav import MavlinkUav
from multibot.ros.ugv import RosUgv


class Ros2Backend(RobotBackend):
    """UGVs over ROS 2 and UAVs over MAVLink, and the clock they share. ``names`` are the
    fleet's robots (default ``uav`` and ``ugv``); each one's settings derive from its name
    (config.py)."""

    name = "ros2"

    def __init__(self, settings: Ros2Settings | None = None,
                 names: Iterable[str] | None = None) -> None:
        self.settings = s = settings or Ros2Settings()
        fleet = s.fleet(names if names is not None else fleet_names(DEFAULT_FLEET))
        self.runtime = RosRuntime(s.node_name)
        self.ugvs: dict[str, RosUgv] = {}
        self.uavs: dict[str, MavlinkUav] = {}
        try:
            self.clock = RosClock(self.runtime, s, self._newly_lost)
            for robot, settings_ in fleet.items():
                if isinstance(settings_, UavSettings):
                    self.uavs[robot] = MavlinkUav(settings_, self.clock, s.watchdog, self.runtime,
                                                  name=robot)
                else:
                    self.ugvs[robot] = RosUgv(self.runtime, settings_, self.clock, s.watchdog,
                                              name=robot)
        except Exception:
            self._close_robots()
            self.runtime.close()
            raise
        self.team = RobotTeam(self.clock, {**self.uavs, **self.ugvs})

    @property
    def ugv(self) -> RosUgv:
        """The only UGV (``LookupError`` in a fleet of several)."""
        return self.team.ugv  # type: ignore[return-value]

    @property
    def uav(self) -> MavlinkUav:
        """The only UAV (``LookupError`` in a fleet of several)."""
        return self.team.uav  # type: ignore[return-value]

    @property
    def links(self) -> list[Any]:
        return [*(u.link for u in self.ugvs.values()), *(u.link for u in self.uavs.values())]

    @property
    def collisions(self) -> int:
        """Bumper contacts of every UGV."""
        return sum(u.collisions for u in self.ugvs.values())

    @classmethod
    def from_file(cls, path: str | Path | None) -> Ros2Backend:
        return cls(Ros2Settings.load(path))

    def _newly_lost(self) -> str | None:
        """The first robot (of those once present) that has just gone silent, if any."""
        for link in self.links:
            reason = link.newly_lost()
            if reason is not None:
                return reason
        return None

    def missing(self) -> list[str]:
        """Why the team is not complete yet (empty when every robot is there)."""
        out = []
        if not self.clock.ticking:
            out.append(self.clock.link.why_absent())
        for link in self.links:
            if not link.present():
                out.append(link.why_absent())
        for name, uav in self.uavs.items():
            if uav.link.present() and uav.missing():
                out.append(f"the {name.upper()} has not sent {', '.join(uav.missing())} yet")
        return out

    def connect(self) -> None:
        """Wait (up to ``connect_timeout`` s) until the clock ticks and both robots report;
        ``RobotLostError`` naming what is missing otherwise."""
        deadline = time.monotonic() + self.settings.connect_timeout
        while True:
            missing = self.missing()
            if not missing:
                return
            if time.monotonic() > deadline:
                raise RobotLostError("; ".join(missing))
            time.sleep(0.05)

    def start(self, realtime_factor: float | None = None) -> None:
        """Remote robots keep their own pace (``realtime_factor`` is ignored): wait for them."""
        self.connect()

    def truth(self) -> dict[str, Pose] | None:
        return None

    def _close_robots(self) -> None:
        for ugv in self.ugvs.values():
            ugv.stop()
        for uav in self.uavs.values():
            uav.close()
        for ugv in self.ugvs.values():
            ugv.close()

    def close(self) -> None:
        self._close_robots()
        self.runtime.close()

    def __enter__(self) -> Ros2Backend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def open_ros2(world: object = None, *, seed: int = 0,
              realtime_factor: float | None = None) -> Ros2Backend:
    """The backend registry's factory: settings from the configuration file (``robots.ros2``),
    the robots the site names (``world.robots``; default ``uav`` and ``ugv``), connected
    (``RobotLostError`` if the robots do not answer). ``seed`` and ``realtime_factor`` belong
    to simulators: the robots are wherever they are."""
    robots = getattr(world, "robots", None)
    backend = Ros2Backend(Ros2Settings.load(),
                          None if robots is None else [r.name for r in robots])
    try:
        backend.connect()
    except Exception:
        backend.close()
        raise
    return backend
