"""Safety limits of the robot layer: geofence, altitude ceiling, speed limits.

Enforced here, in code, whatever the planner said (STYLE.md §5): a task whose parameters fall
outside a limit is refused with a :class:`~multibot.domain.errors.SafetyError` before any robot
moves, never clamped. The robots' limits come from the competency library (``robots.*.limits``),
the geofence from the site the robots work in (``multibot.domain.site``, passed in by whoever
opens the robots); the controllers keep their own set-points within the same numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import SafetyError
from multibot.domain.site import Site
from multibot.robots.interface import Pose

FENCE_BAND = 0.5  # [m] within this of the geofence, velocity towards it is cut (manual control)


@dataclass(frozen=True)
class SafetyLimits:
    half_extent: float  # [m] |x|, |y| of any goal point (arena less its margin)
    altitude_min: float  # [m] UAV
    altitude_max: float  # [m] UAV ceiling
    uav_speed_max: float  # [m/s] horizontal
    ugv_speed_max: float  # [m/s]
    ugv_yaw_rate_max: float  # [rad/s]
    uav_climb_max: float = 1.5  # [m/s] vertical

    @classmethod
    def from_library(cls, library: CompetencyLibrary, site: Site) -> SafetyLimits:
        """The robots' limits of ``library``, the geofence of ``site``."""
        uav, ugv = library.robots["uav"].limits, library.robots["ugv"].limits
        return cls(half_extent=site.half_extent,
                   altitude_min=uav.altitude_min if uav.altitude_min is not None else 0.5,
                   altitude_max=uav.altitude_max if uav.altitude_max is not None else 10.0,
                   uav_speed_max=uav.speed_max, ugv_speed_max=ugv.speed_max,
                   ugv_yaw_rate_max=ugv.yaw_rate_max if ugv.yaw_rate_max is not None else 2.0)

    def check_point(self, robot: str, x: float, y: float) -> None:
        """Geofence: refuse a goal outside the arena (less its margin)."""
        for name, v in (("x", x), ("y", y)):
            if not math.isfinite(v):
                raise SafetyError(f"{robot}: {name}={v!r} is not a finite coordinate")
        h = self.half_extent
        if not (-h <= x <= h and -h <= y <= h):
            raise SafetyError(f"{robot}: point ({x:g}, {y:g}) is outside the geofence "
                              f"(|x|, |y| <= {h:g} m)")

    def check_altitude(self, z: float) -> None:
        """Altitude ceiling and floor for a flying UAV."""
        if not math.isfinite(z):
            raise SafetyError(f"uav: altitude {z!r} is not a finite number")
        if z > self.altitude_max:
            raise SafetyError(f"uav: altitude {z:g} m is above the ceiling of "
                              f"{self.altitude_max:g} m")
        if z < self.altitude_min:
            raise SafetyError(f"uav: altitude {z:g} m is below the minimum of "
                              f"{self.altitude_min:g} m")

    def check_speed(self, robot: str, speed: float) -> None:
        top = self.uav_speed_max if robot == "uav" else self.ugv_speed_max
        if not math.isfinite(speed) or speed <= 0:
            raise SafetyError(f"{robot}: speed {speed!r} must be a positive number")
        if speed > top:
            raise SafetyError(f"{robot}: speed {speed:g} m/s is above the limit of {top:g} m/s")


    def limit_velocity(self, robot: str, pose: Pose | None, vx: float, vy: float = 0.0,
                       vz: float = 0.0, wz: float = 0.0) -> tuple[float, float, float, float]:
        """A velocity command from outside the task handlers (manual control) within the
        limits. UAV (arena frame, ``pose`` its estimate): horizontal speed capped keeping the
        direction, climb capped, components cut that would cross the geofence (within
        ``FENCE_BAND`` of it) or the ceiling. UGV (body frame): speed and turn rate capped.
        Raises ``SafetyError`` for a value that is not a finite number."""
        for v in (vx, vy, vz, wz):
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise SafetyError(f"velocity {v!r} is not a finite number")
        if robot != "uav":
            return _clip(vx, self.ugv_speed_max), 0.0, 0.0, _clip(wz, self.ugv_yaw_rate_max)
        top = self.uav_speed_max
        vx, vy = _clip(vx, top), _clip(vy, top)
        speed = math.hypot(vx, vy)
        if speed > top:
            vx, vy = vx * top / speed, vy * top / speed
        vz = _clip(vz, self.uav_climb_max)
        if pose is not None:
            edge = self.half_extent - FENCE_BAND
            if (pose.x >= edge and vx > 0) or (pose.x <= -edge and vx < 0):
                vx = 0.0
            if (pose.y >= edge and vy > 0) or (pose.y <= -edge and vy < 0):
                vy = 0.0
            if pose.z >= self.altitude_max and vz > 0:
                vz = 0.0
        return float(vx), float(vy), float(vz), float(wz)


def _clip(value: float, limit: float) -> float:
    return float(max(-limit, min(limit, value)))


def check_params(library: CompetencyLibrary, limits: SafetyLimits, robot: str, task: str,
                 params: dict[str, Any]) -> None:
    """Every parameter of a task code against its competency spec and the safety limits."""
    spec = library.task_spec(robot, task)
    if spec is None:
        raise SafetyError(f"{robot} has no task {task!r}")
    unknown = sorted(set(params) - set(spec.params))
    if unknown:
        raise SafetyError(f"{robot}.{task}: unknown parameter(s) {', '.join(unknown)}")
    for name, ps in spec.params.items():
        if name not in params:
            if ps.required:
                raise SafetyError(f"{robot}.{task}: missing parameter {name!r}")
            continue
        v = params[name]
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise SafetyError(f"{robot}.{task}: {name}={v!r} is not a number")
        if ps.type == "int" and int(v) != v:
            raise SafetyError(f"{robot}.{task}: {name}={v!r} must be a whole number")
    # the named safety limits first, so that the reason says which limit
    if "x" in params and "y" in params:
        limits.check_point(robot, float(params["x"]), float(params["y"]))
    for key in ("z", "altitude"):
        if key in params and robot == "uav":
            limits.check_altitude(float(params[key]))
    if "speed" in params:
        limits.check_speed(robot, float(params["speed"]))
    for name, ps in spec.params.items():
        v = params.get(name)
        if v is None:
            continue
        if ps.min is not None and v < ps.min or ps.max is not None and v > ps.max:
            lo = "-inf" if ps.min is None else f"{ps.min:g}"
            hi = "inf" if ps.max is None else f"{ps.max:g}"
            raise SafetyError(f"{robot}.{task}: {name}={v:g} is outside {lo}..{hi}")
