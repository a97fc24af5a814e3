"""Safety limits of the robot layer: geofence, altitude ceiling, speed limits.

Enforced here, in code, whatever the planner said (STYLE.md §5): a task whose parameters fall
outside a limit is refused with a :class:`~multibot.domain.errors.SafetyError` before any robot
moves, never clamped. The robots' limits come from the competency library (``robots.*.limits``),
the geofence from the site the robots work in (``multibot.domain.site``, passed in by whoever
opens the robots); the controllers keep their own set-points within the same numbers.

The fence is predictive for every velocity command, whoever sends it (a mission's controller,
manual control, a remote robot's adapter): :meth:`SafetyLimits.fence_uav` and
:meth:`SafetyLimits.fence_ugv` cut a command so that the robot, reacting within ``reaction``
seconds and braking at the deceleration the limits count on, stops inside the fence and under
the ceiling: ``v * t + v^2 / (2 a) <= d`` for the distance ``d`` left to the fence along the
motion. Given the robot's measured velocity too, a robot already faster than that towards the
fence (its controller lags the command) is told to stop on that axis: it brakes at its own
maximum, which the limits undercount.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import SafetyError
from multibot.domain.site import Site
from multibot.robots.interface import Pose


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
    reaction: float = 0.35  # [s] until a command takes effect (control period + response lag)
    ugv_clearance: float = 0.4  # [m] of the UGV's centre from the walls (its footprint: 0.35)
    fence_margin: float = 0.15  # [m] the UAV aims to stop this far inside (controller bias)

    @classmethod
    def from_library(cls, library: CompetencyLibrary, site: Site) -> SafetyLimits:
        """The robots' limits of ``library``, the geofence of ``site``."""
        uav, ugv = library.robots["uav"].limits, library.robots["ugv"].limits
        return cls(half_extent=site.half_extent, arena_half=site.half,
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

    def fence_uav(self, x: float, y: float, z: float, vx: float, vy: float, vz: float,
                  measured: tuple[float, float, float] | None = None,
                  ) -> tuple[float, float, float]:
        """The arena-frame velocity [m/s] closest to (vx, vy, vz), axis by axis, from which the
        UAV at (x, y, z) [m], moving at ``measured`` (vx, vy, vz) [m/s] if known, still stops
        inside the geofence and under the ceiling."""
        h, t = self.half_extent, self.reaction
        mx, my, mz = measured if measured is not None else (None, None, None)
        m = self.fence_margin
        vx = _cap_axis(x, vx, mx, -h, h, self.uav_brake, t, m)
        vy = _cap_axis(y, vy, my, -h, h, self.uav_brake, t, m)
        vz = _cap_axis(z, vz, mz, -math.inf, self.altitude_max, self.uav_climb_brake, t, m)
        return vx, vy, vz

    def fence_ugv(self, x: float, y: float, yaw: float, linear: float,
                  measured: float | None = None) -> float:
        """The forward speed [m/s] closest to ``linear`` from which the UGV at (x, y) [m],
        heading ``yaw`` [rad] and moving at ``measured`` [m/s] if known, still stops inside its
        fence along its line of travel."""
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
        safe = stopping_speed(distance, self.ugv_brake, self.reaction)
        if measured is not None and sign * measured > safe:
            return 0.0
        return sign * min(abs(linear), safe)

    def limit_velocity(self, robot: str, pose: Pose | None, vx: float, vy: float = 0.0,
                       vz: float = 0.0, wz: float = 0.0,
                       measured: tuple[float, float, float] | None = None,
                       ) -> tuple[float, float, float, float]:
        """A velocity command from outside the task handlers (manual control) within the
        limits. UAV (arena frame, ``pose`` its estimate, ``measured`` its velocity): horizontal
        speed capped keeping the direction, climb capped, then the predictive fence
        (:meth:`fence_uav`). UGV (body frame; ``measured[0]`` its forward speed): speed and turn
        rate capped, then :meth:`fence_ugv`. Raises ``SafetyError`` for a value that is not a
        finite number."""
        for v in (vx, vy, vz, wz):
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise SafetyError(f"velocity {v!r} is not a finite number")
        if robot != "uav":
            linear = _clip(vx, self.ugv_speed_max)
            if pose is not None:
                linear = self.fence_ugv(pose.x, pose.y, pose.yaw, linear,
                                        measured=None if measured is None else measured[0])
            return linear, 0.0, 0.0, _clip(wz, self.ugv_yaw_rate_max)
        top = self.uav_speed_max
        vx, vy = _clip(vx, top), _clip(vy, top)
        speed = math.hypot(vx, vy)
        if speed > top:
            vx, vy = vx * top / speed, vy * top / speed
        vz = _clip(vz, self.uav_climb_max)
        if pose is not None:
            vx, vy, vz = self.fence_uav(pose.x, pose.y, pose.z, vx, vy, vz, measured=measured)
        return float(vx), float(vy), float(vz), float(wz)



def stopping_speed(distance: float, brake: float, reaction: float) -> float:
    """The highest speed [m/s] from which a robot that reacts after ``reaction`` [s] and then
    brakes at ``brake`` [m/s^2] stops within ``distance`` [m]."""
    if not distance > 0:  # NaN too
        return 0.0
    if math.isinf(distance):
        return math.inf
    return brake * (-reaction + math.sqrt(reaction * reaction + 2.0 * distance / brake))


def _allowed(distance: float, measured: float | None, brake: float, reaction: float,
             margin: float) -> float:
    """The fastest velocity [m/s] towards a side of the fence ``distance`` [m] away that still
    stops ``margin`` [m] before it; negative (move away) once the robot is inside the margin.
    A robot measured faster than that (its controller lags) is asked for less by its excess."""
    d = distance - margin
    safe = stopping_speed(d, brake, reaction) if d > 0 else d / reaction
    if measured is not None and measured > safe:
        safe -= measured - safe
    return safe


def _cap_axis(p: float, v: float, measured: float | None, lo: float, hi: float, brake: float,
              reaction: float, margin: float) -> float:
    """One axis of the fence, both sides: ``v`` within what stops before either."""
    up = _allowed(hi - p, measured, brake, reaction, margin)
    down = _allowed(p - lo, None if measured is None else -measured, brake, reaction, margin)
    return max(-down, min(v, up))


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
