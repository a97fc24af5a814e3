"""Manual control for the paper's human baselines (§3.2, Figure 11): the operator's sticks.

Participant Control drives both robots by hand; Mix Control lets the operator drive the UGV while
MultiBotGPT flies the UAV. Commands go to the drivers of ``RobotTeam``
(multibot/robots/interface.py) clamped to the competency library's speed [m/s] and yaw rate
[rad/s], and through the robot layer's predictive geofence (``SafetyLimits.fence_uav`` /
``fence_ugv``): a robot driven at full speed at a wall or the ceiling brakes in time.
A dead-man timer stops a robot whose commands stop coming (a lost key-up, a closed tab).
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from multibot.core.competency import CompetencyLibrary
from multibot.core.errors import RefusalError
from multibot.robots.control.limits import SafetyLimits
from multibot.robots.interface import FlightMode, RobotTeam
from multibot.robots.site import Site

VERTICAL_SPEED_MAX = 1.0  # [m/s] UAV climb/descent in manual flight
YAW_RATE_MAX = 1.0  # [rad/s] when the library gives none
TAKEOFF_ALTITUDE = 3.0  # [m] the takeoff button's altitude (the library's default takeoff)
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


def _clip(value: float, limit: float) -> float:
    if not math.isfinite(value):
        raise RefusalError(f"velocity {value!r} is not a finite number")
    return float(max(-limit, min(limit, value)))


class ManualControl:
    """Clamped velocity commands for the robots the current mode hands to the operator."""

    def __init__(self, team: RobotTeam, library: CompetencyLibrary, *,
                 timeout: float = DEADMAN_TIMEOUT,
                 audit: Callable[..., None] | None = None) -> None:
        self.team = team
        self._audit = audit  # every change of command and every action (the audit log)
        self.library = library
        self.limits = SafetyLimits.from_library(  # the library's arena is the world's site
            library, Site(library.arena.size, library.arena.margin))
        self.timeout = timeout  # [s]
        self.allowed: frozenset[str] = frozenset()
        self._reason = "manual control is off in this mode"
        self._lock = threading.Lock()
        self._last: dict[str, float] = {}  # robot -> monotonic time of its last non-zero command
        self.latest: dict[str, ManualCommand] = {}

    def allow(self, robots: set[str] | frozenset[str], reason: str = "") -> None:
        """Hand these robots to the operator; the others stop if they were driven by hand."""
        with self._lock:
            taken = set(self._last) - set(robots)
            self.allowed = frozenset(robots)
            self._reason = reason or "manual control is off in this mode"
        for robot in taken:
            self._halt(robot)

    def command(self, robot: str, *, vx: float = 0.0, vy: float = 0.0, vz: float = 0.0,
                wz: float = 0.0) -> ManualCommand:
        """Clamp and send one velocity command; raises ``RefusalError`` if not allowed."""
        self._check(robot)
        limits = self.library.robots[robot].limits
        yaw_max = limits.yaw_rate_max or YAW_RATE_MAX
        if robot == "uav" and self.team.uav.status().mode in (FlightMode.LANDED, None):
            raise RefusalError("the UAV is on the ground: take off first (button or T)")
        if robot == "uav":
            vx, vy = _clip(vx, limits.speed_max), _clip(vy, limits.speed_max)
            speed = math.hypot(vx, vy)
            if speed > limits.speed_max:  # keep the direction, cap the magnitude
                vx, vy = vx * limits.speed_max / speed, vy * limits.speed_max / speed
            odom = self.team.uav.odometry()
            pose, twist = odom.pose, odom.twist
            vx, vy, vz = self.limits.fence_uav(pose.x, pose.y, pose.z, vx, vy,
                                               _clip(vz, VERTICAL_SPEED_MAX),
                                               measured=(twist.vx, twist.vy, twist.vz))
            cmd = ManualCommand(robot, vx, vy, vz, _clip(wz, yaw_max))
            self.team.uav.set_velocity(cmd.vx, cmd.vy, cmd.vz, cmd.wz)
        else:
            odom = self.team.ugv.odometry()
            linear = self.limits.fence_ugv(odom.pose.x, odom.pose.y, odom.pose.yaw,
                                           _clip(vx, limits.speed_max), measured=odom.twist.vx)
            cmd = ManualCommand(robot, vx=linear, wz=_clip(wz, yaw_max))
            if cmd.is_zero:
                self.team.ugv.stop()
            else:
                self.team.ugv.cmd_vel(cmd.vx, cmd.wz)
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

    def takeoff(self, altitude: float = TAKEOFF_ALTITUDE) -> None:
        """Lift off to ``altitude`` [m]; in the air already, nothing changes (a take-off
        never sends a flying UAV down to the take-off altitude)."""
        self._check("uav")
        mode = self.team.uav.status().mode
        if mode in (FlightMode.FLYING, FlightMode.TAKING_OFF):
            z = self.team.uav.odometry().pose.z
            raise RefusalError(f"the UAV is already in the air ({z:.1f} m)")
        self.limits.check_altitude(altitude)
        self._record("uav", "takeoff", altitude=altitude)
        if mode in (FlightMode.LANDED, None):
            self.team.uav.arm()
        self.team.uav.takeoff(altitude)

    def land(self) -> None:
        self._check("uav")
        self._record("uav", "land")
        self.team.uav.land()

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
        if robot not in ("uav", "ugv"):
            raise RefusalError(f"no robot {robot!r} to drive: uav or ugv")
        if robot not in self.allowed:
            raise RefusalError(
                f"the {robot.upper()} is not under manual control: {self._reason}")

    def _halt(self, robot: str) -> None:
        with self._lock:
            self._last.pop(robot, None)
            self.latest[robot] = ManualCommand(robot)
        if robot == "uav":
            self.team.uav.hold()
        else:
            self.team.ugv.stop()
