"""Manual control for the paper's human baselines (§3.2, Figure 11): the operator's sticks.

Participant Control drives both robots by hand; Mix Control lets the operator drive the UGV while
MultiBotGPT flies the UAV. Commands go through the robot layer (``RobotLayer.drive``), which holds
them to the same safety limits as the missions (multibot/robots/control/limits.py): speed [m/s],
turn rate [rad/s], and the predictive geofence and ceiling (a robot driven at full speed at a wall
or the ceiling brakes in time). Here only the sticks' own range is set (climb and UAV yaw rate),
and a dead-man timer stops a robot whose commands stop coming (a lost key-up, a closed tab).
Every change of command and every action goes to ``audit`` (the session's audit log).

In a fleet the operator drives any robot of a type the mode hands over (``allow`` takes types:
``ugv`` is every UGV), by name (``uav2``); an unknown name is a refusal and nothing moves.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from multibot.domain.errors import RefusalError
from multibot.domain.fleet import robot_type
from multibot.robots.control.uav import DEFAULT_TAKEOFF_ALTITUDE
from multibot.robots.interface import FlightMode
from multibot.robots.layer import RobotLayer

VERTICAL_SPEED_MAX = 1.0  # [m/s] the sticks' range for UAV climb/descent
YAW_RATE_MAX = 1.0  # [rad/s] the sticks' range for the UAV's yaw rate
DEADMAN_TIMEOUT = 0.6  # [s] without a command -> the robot stops


@dataclass(frozen=True)
class ManualCommand:
    """A velocity command after clamping. UAV: arena-frame vx, vy, vz [m/s] and yaw rate wz
    [rad/s]. UGV: forward speed vx [m/s] and turn rate wz [rad/s]."""

    robot: str
    vx: float = 0.0
    vy: float = 0.0
    vz: float = 0.0
    wz: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return {"robot": self.robot, "vx": self.vx, "vy": self.vy, "vz": self.vz, "wz": self.wz}

    @property
    def is_zero(self) -> bool:
        return self.vx == self.vy == self.vz == self.wz == 0.0


def _stick(value: float, limit: float) -> float:
    """A stick value within its range (non-numbers are left to the safety limits to refuse)."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        return value
    return float(max(-limit, min(limit, value)))


class ManualControl:
    """Clamped velocity commands for the robots the current mode hands to the operator
    (``allowed``: robot types; every robot of such a type may be driven)."""

    def __init__(self, layer: RobotLayer, *, timeout: float = DEADMAN_TIMEOUT,
                 audit: Callable[..., None] | None = None) -> None:
        self.layer = layer
        self._audit = audit  # every change of command and every action (the audit log)
        self.timeout = timeout  # [s]
        self.allowed: frozenset[str] = frozenset()
        self._reason = "manual control is off in this mode"
        self._lock = threading.Lock()
        self._last: dict[str, float] = {}  # robot -> monotonic time of its last non-zero command
        self.latest: dict[str, ManualCommand] = {}

    def allow(self, robots: set[str] | frozenset[str], reason: str = "") -> None:
        """Hand the robots of these types to the operator; the others stop if they were
        driven by hand."""
        with self._lock:
            taken = {r for r in self._last if robot_type(r) not in robots}
            self.allowed = frozenset(robots)
            self._reason = reason or "manual control is off in this mode"
        for robot in taken:
            self._halt(robot)

    def command(self, robot: str, *, vx: float = 0.0, vy: float = 0.0, vz: float = 0.0,
                wz: float = 0.0) -> ManualCommand:
        """Clamp and send one velocity command; raises ``RefusalError`` if not allowed."""
        self._check(robot)
        if robot_type(robot) == "uav":
            if self.layer.team.robots[robot].status().mode in (FlightMode.LANDED, None):
                raise RefusalError(f"the {robot.upper()} is on the ground: take off first "
                                  "(button or T)")
            vz, wz = _stick(vz, VERTICAL_SPEED_MAX), _stick(wz, YAW_RATE_MAX)
        cmd = ManualCommand(robot, *self.layer.drive(robot, vx, vy, vz, wz))
        with self._lock:
            changed = self.latest.get(robot) != cmd
            self.latest[robot] = cmd
            if cmd.is_zero:
                self._last.pop(robot, None)
            else:
                self._last[robot] = time.monotonic()
        if changed:
            self._record(robot, "velocity", asked={"vx": vx, "vy": vy, "vz": vz, "wz": wz},
                         sent=cmd.to_dict())
        return cmd

    def _record(self, robot: str, action: str, **fields: Any) -> None:
        if self._audit is not None:
            self._audit(robot=robot, action=action, **fields)

    def takeoff(self, altitude: float = DEFAULT_TAKEOFF_ALTITUDE, robot: str = "uav") -> None:
        """Lift ``robot`` (a UAV) off to ``altitude`` [m]; in the air already, refused (a
        take-off never sends a flying UAV down to the take-off altitude)."""
        self._check_uav(robot)
        self._record(robot, "takeoff", altitude=altitude)
        self.layer.takeoff_now(altitude, robot)

    def land(self, robot: str = "uav") -> None:
        """``robot`` (a UAV) lands now."""
        self._check_uav(robot)
        self._record(robot, "land")
        self.layer.land_now(robot)

    def tick(self) -> list[str]:
        """Dead-man check; call a few times a second. Returns the robots it stopped."""
        now = time.monotonic()
        with self._lock:
            stale = [r for r, t in self._last.items() if now - t > self.timeout]
        for robot in stale:
            self._record(robot, "dead-man stop", after=self.timeout)
            self._halt(robot)
        return stale

    def release_all(self) -> None:
        """Stop every robot that is being driven by hand (STOP, mode change, shutdown)."""
        with self._lock:
            robots = list(self._last)
        for robot in robots:
            self._halt(robot)

    # ------------------------------------------------------------------ internals
    def _check(self, robot: str) -> None:
        names = list(self.layer.team.robots)
        if robot not in names:
            raise RefusalError(f"no robot {robot!r} to drive: the robots are {', '.join(names)}")
        if robot_type(robot) not in self.allowed:
            raise RefusalError(
                f"the {robot.upper()} is not under manual control: {self._reason}")

    def _check_uav(self, robot: str) -> None:
        self._check(robot)
        if robot_type(robot) != "uav":
            raise RefusalError(f"{robot} is not a UAV: only a UAV takes off or lands")

    def _halt(self, robot: str) -> None:
        with self._lock:
            self._last.pop(robot, None)
            self.latest[robot] = ManualCommand(robot)
        self.layer.halt_robot(robot)
