"""UAV basic control on top of the flight controller's offboard set-points (the role PX4 plays
in the paper, §2.2.2): take-off, fly to a point within the speed limit, hold, land.

Cruise uses velocity set-points from a braking-curve profile ``v = min(v_max, sqrt(2 a d), k d)``,
so the layer, not the flight controller, enforces the horizontal and vertical speed limits; the
last few decimetres use a position set-point to settle. State comes from the UAV's own estimate
(``odometry()``), never from ground truth. Every velocity set-point passes the predictive
geofence of ``SafetyLimits`` (multibot/robots/control/limits.py) on its way to the driver.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from multibot.domain.angles import wrap_angle
from multibot.robots.control.limits import SafetyLimits
from multibot.robots.control.state import NavState
from multibot.robots.interface import FlightMode, Odometry, Pose, UavDriver

DEFAULT_TAKEOFF_ALTITUDE = 3.0  # [m] take-off without an altitude (CONTRACT: takeoff default)


@dataclass(frozen=True)
class UavConfig:
    speed_max: float = 4.0  # [m/s] horizontal cruise (<= the safety limit)
    climb_max: float = 1.5  # [m/s] vertical
    brake: float = 2.5  # [m/s^2] deceleration of the approach profile (35 deg tilt gives ~7)
    gain: float = 1.5  # [1/s] speed per metre of remaining distance near the goal
    settle_radius: float = 0.25  # [m] switch to a position set-point inside this distance
    tolerance: float = 0.15  # [m] arrived when this close ...
    settle_speed: float = 0.25  # [m/s] ... and this slow
    takeoff_tolerance: float = 0.15  # [m]
    yaw_rate_max: float = 1.5  # [rad/s]
    default_altitude: float = DEFAULT_TAKEOFF_ALTITUDE  # [m] implicit take-off altitude


class UavPilot:
    """Offboard control of one quadrotor."""

    def __init__(self, driver: UavDriver, config: UavConfig | None = None,
                 limits: SafetyLimits | None = None) -> None:
        self.driver = driver
        self.config = config or UavConfig()
        self.limits = limits
        self.target: tuple[float, float, float] | None = None
        self.speed = self.config.speed_max
        self.yaw: float | None = None
        self._settling = False
        self.brake = self.config.brake
        # in a fleet: (pose, vx, vy) -> the horizontal velocity that keeps clear of the others
        self.separation: Callable[[Pose, float, float], tuple[float, float]] | None = None

    def odometry(self) -> Odometry:
        return self.driver.odometry()

    def flying(self) -> bool:
        return self.driver.status().mode == FlightMode.FLYING

    def landed(self) -> bool:
        mode = self.driver.status().mode
        return mode in (FlightMode.LANDED, None) and self.driver.odometry().pose.z < 0.2

    # ------------------------------------------------------------------ take-off
    def begin_takeoff(self, altitude: float) -> None:
        """Arm and climb if landed; otherwise change altitude where it is."""
        pose = self.odometry().pose
        self.target = (pose.x, pose.y, altitude)
        self.yaw = None
        if self.driver.status().mode in (FlightMode.LANDED, FlightMode.LANDING):
            self.driver.arm()
            self.driver.takeoff(altitude)
            self._settling = True
        else:
            self._settling = False

    def step_takeoff(self) -> NavState:
        assert self.target is not None
        if not self._settling:
            return self.step_goto()
        odom = self.odometry()
        status = self.driver.status()
        if status.mode == FlightMode.FLYING and \
                abs(odom.pose.z - self.target[2]) < self.config.takeoff_tolerance and \
                abs(odom.twist.vz) < self.config.settle_speed:
            return NavState.ARRIVED
        return NavState.RUNNING

    # ------------------------------------------------------------------ go to
    def begin_goto(self, x: float, y: float, z: float, speed: float | None = None,
                   yaw: float | None = None, brake: float | None = None) -> None:
        """Fly to (x, y, z) [m] at up to ``speed`` [m/s], turning to ``yaw`` [rad] if given,
        braking at ``brake`` [m/s^2] (default: the configured profile)."""
        self.target = (x, y, z)
        self.brake = self.config.brake if brake is None or brake <= 0 else brake
        self.yaw = yaw
        self.speed = min(speed or self.config.speed_max, self.config.speed_max)
        self._settling = False

    def step_goto(self) -> NavState:
        """One control step towards ``target``; ARRIVED once within tolerance and settled."""
        assert self.target is not None
        cfg = self.config
        odom = self.odometry()
        p, t = odom.pose, self.target
        dx, dy, dz = t[0] - p.x, t[1] - p.y, t[2] - p.z
        dxy = math.hypot(dx, dy)
        d = math.sqrt(dxy * dxy + dz * dz)
        v = odom.twist
        speed = math.sqrt(v.vx * v.vx + v.vy * v.vy + v.vz * v.vz)
        yaw_err = wrap_angle(self.yaw - p.yaw) \
            if self.yaw is not None else 0.0
        if d < cfg.tolerance and speed < cfg.settle_speed and abs(yaw_err) < 0.1:
            self.driver.set_position(*t, yaw=self.yaw)
            return NavState.ARRIVED
        if d < cfg.settle_radius or self._settling:
            self._settling = d < 2 * cfg.settle_radius
            self.driver.set_position(*t, yaw=self.yaw)
            return NavState.RUNNING
        vh = min(self.speed, math.sqrt(2 * self.brake * dxy), cfg.gain * dxy)
        vz = max(-cfg.climb_max, min(cfg.climb_max, cfg.gain * dz))
        vx, vy = (vh * dx / dxy, vh * dy / dxy) if dxy > 1e-6 else (0.0, 0.0)
        if self.separation is not None:
            vx, vy = self.separation(p, vx, vy)
        if self.limits is not None:
            vx, vy, vz = self.limits.fence_uav(p.x, p.y, p.z, vx, vy, vz,
                                               measured=(v.vx, v.vy, v.vz))
        self.driver.set_velocity(vx, vy, vz, max(-cfg.yaw_rate_max,
                                                 min(cfg.yaw_rate_max, 2.0 * yaw_err)))
        return NavState.RUNNING

    def hold(self) -> None:
        self.target = None
        self.driver.hold()

    def land(self) -> None:
        self.target = None
        self.driver.land()
