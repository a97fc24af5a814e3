"""The ``ros2`` robot backend: the team behind the seam, talking ROS 2 (UGV, cameras, clock)
and MAVLink (UAV) to robots in other processes, here or (configured) on the robots themselves.

The shape every backend has (shared decision, COMMON.md): ``.team``, ``.truth()`` (None: a real
robot has no ground truth), ``.start(realtime_factor)`` (the robots keep their own pace; this
waits until they are all there) and ``.close()``.
"""

from __future__ import annotations

import time
from pathlib import Path

from multibot.domain.errors import RobotLostError
from multibot.robots.interface import Pose, RobotBackend, RobotTeam
from multibot.ros.config import Ros2Settings
from multibot.ros.node import RosClock, RosRuntime
from multibot.ros.uav import MavlinkUav
from multibot.ros.ugv import RosUgv


class Ros2Backend(RobotBackend):
    """One UGV over ROS 2 and one UAV over MAVLink, and the clock they share."""

    name = "ros2"

    def __init__(self, settings: Ros2Settings | None = None) -> None:
        self.settings = s = settings or Ros2Settings()
        self.runtime = RosRuntime(s.node_name)
        try:
            self.clock = RosClock(self.runtime, s, self._newly_lost)
            self.ugv = RosUgv(self.runtime, s.ugv, self.clock, s.watchdog)
            self.uav = MavlinkUav(s.uav, self.clock, s.watchdog, self.runtime)
        except Exception:
            self.runtime.close()
            raise
        self.team = RobotTeam(self.clock, {"uav": self.uav, "ugv": self.ugv})

    @classmethod
    def from_file(cls, path: str | Path | None) -> Ros2Backend:
        return cls(Ros2Settings.load(path))

    def _newly_lost(self) -> str | None:
        """The first robot (of those once present) that has just gone silent, if any."""
        for link in (self.ugv.link, self.uav.link):
            reason = link.newly_lost()
            if reason is not None:
                return reason
        return None

    def missing(self) -> list[str]:
        """Why the team is not complete yet (empty when every robot is there)."""
        out = []
        if not self.clock.ticking:
            out.append(self.clock.link.why_absent())
        for link in (self.ugv.link, self.uav.link):
            if not link.present():
                out.append(link.why_absent())
        if self.uav.link.present() and self.uav.missing():
            out.append(f"the UAV has not sent {', '.join(self.uav.missing())} yet")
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

    def close(self) -> None:
        self.ugv.stop()
        self.uav.close()
        self.ugv.close()
        self.runtime.close()

    def __enter__(self) -> Ros2Backend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def open_ros2(world: object = None, *, seed: int = 0,
              realtime_factor: float | None = None) -> Ros2Backend:
    """The backend registry's factory: settings from the configuration file (``robots.ros2``),
    connected (``RobotLostError`` if the robots do not answer). ``world``, ``seed`` and
    ``realtime_factor`` belong to simulators: the robots are wherever they are."""
    backend = Ros2Backend(Ros2Settings.load())
    try:
        backend.connect()
    except Exception:
        backend.close()
        raise
    return backend
