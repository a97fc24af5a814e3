"""Safety limits of the robot layer: geofence, altitude ceiling, speed limits.

Enforced here, in code, whatever the planner said (STYLE.md §5): a task whose parameters fall
outside a limit is refused with a :class:`~multibot.core.errors.SafetyError` before any robot
moves, never clamped. The limits come from the competency library (``robots.*.limits``,
``arena``); the controllers keep their own set-points within the same numbers.

The fence is predictive for every velocity command, whoever sends it (a mission's controller,
manual control, a remote robot's adapter): :meth:`SafetyLimits.fence_uav` and
:meth:`SafetyLimits.fence_ugv` cut a command so that the robot, reacting within ``reaction``
seconds and braking at the deceleration the limits count on, stops inside the fence and under
the ceiling: ``v * t + v^2 / (2 a) <= d`` for the distance ``d`` left to the fence along the
motion.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from multibot.core.competency import CompetencyLibrary
from multibot.core.errors import SafetyError


@dataclass(frozen=True)
class SafetyLimits:
    half_extent: float  # [m] |x|, |y| of any goal point (arena less its margin)
    altitude_min: float  # [m] UAV
    altitude_max: float  # [m] UAV ceiling
    uav_speed_max: float  # [m/s] horizontal
    ugv_speed_max: float  # [m/s]
    ugv_yaw_rate_max: float  # [rad/s]
    uav_climb_max: float = 1.5  # [m/s] vertical
    arena_half: float = 10.0  # [m] the walls
    # what the predictive fence counts on (below what the vehicles manage: the quadrotor brakes
    # at g tan(35 deg) ~ 6.9 m/s^2 horizontally, the UGV at 1.0 m/s^2)
    uav_brake: float = 4.0  # [m/s^2] horizontal, along each axis
    uav_climb_brake: float = 2.0  # [m/s^2] vertical, under the ceiling
    ugv_brake: float = 0.8  # [m/s^2]
    reaction: float = 0.3  # [s] until a new command takes effect (control period + response)
    ugv_clearance: float = 0.4  # [m] of the UGV's centre from the walls (its footprint: 0.35)

    @classmethod
    def from_library(cls, library: CompetencyLibrary) -> SafetyLimits:
        uav, ugv = library.robots["uav"].limits, library.robots["ugv"].limits
        return cls(half_extent=library.arena.half_extent, arena_half=library.arena.size / 2,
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


    # ------------------------------------------------------------------ predictive fence
    @property
    def ugv_fence(self) -> float:
        """[m] |x|, |y| the UGV's centre stays within."""
        return min(self.half_extent, self.arena_half - self.ugv_clearance)

    def fence_uav(self, x: float, y: float, z: float, vx: float, vy: float,
                  vz: float) -> tuple[float, float, float]:
        """The arena-frame velocity [m/s] closest to (vx, vy, vz), axis by axis, from which the
        UAV at (x, y, z) [m] still stops inside the geofence and under the ceiling."""
        h, t = self.half_extent, self.reaction
        vx = _cap_axis(x, vx, -h, h, self.uav_brake, t)
        vy = _cap_axis(y, vy, -h, h, self.uav_brake, t)
        if vz > 0:
            vz = min(vz, stopping_speed(self.altitude_max - z, self.uav_climb_brake, t))
        return vx, vy, vz

    def fence_ugv(self, x: float, y: float, yaw: float, linear: float) -> float:
        """The forward speed [m/s] closest to ``linear`` from which the UGV at (x, y) [m],
        heading ``yaw`` [rad], still stops inside its fence along its line of travel."""
        if linear == 0.0:
            return 0.0
        sign = 1.0 if linear > 0 else -1.0
        ux, uy = sign * math.cos(yaw), sign * math.sin(yaw)
        h = self.ugv_fence
        distance = math.inf  # along the line of travel to the first side of the fence
        for p, u in ((x, ux), (y, uy)):
            if abs(u) > 1e-9:
                left = (h - p) if u > 0 else (p + h)
                distance = min(distance, left / abs(u))
        return sign * min(abs(linear), stopping_speed(distance, self.ugv_brake, self.reaction))


def stopping_speed(distance: float, brake: float, reaction: float) -> float:
    """The highest speed [m/s] from which a robot that reacts after ``reaction`` [s] and then
    brakes at ``brake`` [m/s^2] stops within ``distance`` [m]."""
    if not distance > 0:  # NaN too
        return 0.0
    if math.isinf(distance):
        return math.inf
    return brake * (-reaction + math.sqrt(reaction * reaction + 2.0 * distance / brake))


def _cap_axis(p: float, v: float, lo: float, hi: float, brake: float, reaction: float) -> float:
    if v > 0:
        return min(v, stopping_speed(hi - p, brake, reaction))
    if v < 0:
        return max(v, -stopping_speed(p - lo, brake, reaction))
    return v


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
