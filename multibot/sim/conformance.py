"""A conformance check for any backend behind the robot seam (simulator, ROS, MAVLink).

In the manner of Gymnasium's ``utils/env_checker.py``: it drives a ``RobotTeam`` through the
seam only and raises ``ConformanceError`` naming the first broken promise of
multibot/robots/interface.py. ``check_team(team)`` only reads sensors and lets time pass;
``active=True`` also arms, takes off, lands and drives a little (for a simulator, or a robot in a
safe place).
"""

from __future__ import annotations

import math

import numpy as np

from multibot.domain.errors import RefusalError
from multibot.robots.interface import (
    CameraImage,
    Clock,
    FlightMode,
    Imu,
    LaserScan,
    Odometry,
    RobotStatus,
    RobotTeam,
    UavDriver,
    UgvDriver,
)


class ConformanceError(AssertionError):
    """The backend breaks a promise of the seam; the message says which."""


def _require(ok: bool, what: str) -> None:
    if not ok:
        raise ConformanceError(what)


def _finite(*values: float) -> bool:
    return all(isinstance(v, int | float) and math.isfinite(v) for v in values)


def _check_odometry(odo: object, who: str, now: float) -> None:
    _require(isinstance(odo, Odometry), f"{who}.odometry() must return Odometry")
    assert isinstance(odo, Odometry)
    p, t = odo.pose, odo.twist
    _require(_finite(odo.stamp, p.x, p.y, p.z, p.roll, p.pitch, p.yaw, t.vx, t.vy, t.vz, t.wz),
             f"{who}.odometry() has a non-finite field")
    _require(odo.stamp <= now + 1e-9, f"{who}.odometry() is stamped in the future")
    _require(-math.pi - 1e-9 <= p.yaw <= math.pi + 1e-9, f"{who}.odometry() yaw not in [-pi, pi]")


def _check_frame(frame: object, who: str, now: float) -> None:
    if frame is None:
        return
    _require(isinstance(frame, CameraImage), f"{who}.camera() must return CameraImage or None")
    assert isinstance(frame, CameraImage)
    img, info = frame.image, frame.info
    _require(isinstance(img, np.ndarray) and img.dtype == np.uint8 and img.ndim == 3
             and img.shape == (info.height, info.width, 3),
             f"{who}.camera() image must be uint8 (height, width, 3) as its CameraInfo says")
    _require(info.fx > 0 and info.fy > 0, f"{who}.camera() CameraInfo needs positive focal lengths")
    r = np.asarray(info.rotation_body, float).reshape(3, 3)
    _require(np.allclose(r @ r.T, np.eye(3), atol=1e-6) and np.linalg.det(r) > 0,
             f"{who}.camera() rotation_body is not a rotation")
    _require(frame.stamp <= now + 1e-9, f"{who}.camera() frame is stamped in the future")
    _require(not img.flags.writeable, f"{who}.camera() must hand out a read-only image")
    grey = frame.grey
    _require(isinstance(grey, np.ndarray) and grey.dtype == np.uint8
             and grey.shape == (info.height, info.width) and not grey.flags.writeable,
             f"{who}.camera() grey image must be read-only uint8 (height, width)")


def _check_status(status: object, who: str, uav: bool) -> None:
    _require(isinstance(status, RobotStatus), f"{who}.status() must return RobotStatus")
    assert isinstance(status, RobotStatus)
    _require(0.0 <= status.battery <= 1.0, f"{who}.status() battery must be a fraction")
    if uav:
        _require(isinstance(status.mode, FlightMode), f"{who}.status() must carry a FlightMode")
    _require(status.collisions >= 0, f"{who}.status() collisions must count up from 0")


def check_team(team: RobotTeam, *, active: bool = False) -> None:
    """Raise ``ConformanceError`` unless ``team`` keeps the seam's promises."""
    _require(isinstance(team, RobotTeam), "a backend hands out a RobotTeam")
    clock, uav, ugv = team.clock, team.uav, team.ugv
    _require(isinstance(clock, Clock), "team.clock must be a Clock")
    _require(isinstance(uav, UavDriver), "team.uav must be a UavDriver")
    _require(isinstance(ugv, UgvDriver), "team.ugv must be a UgvDriver")
    t0 = clock.now()
    clock.sleep(0.2)
    now = clock.now()
    _require(now >= t0 + 0.2 - 1e-6, "Clock.sleep(0.2) must let 0.2 s pass")
    for who, driver in (("uav", uav), ("ugv", ugv)):
        odometry = driver.odometry()
        _check_odometry(odometry, who, clock.now())
    imu = uav.imu()
    _require(isinstance(imu, Imu) and len(imu.angular_velocity) == 3
             and len(imu.linear_acceleration) == 3, "uav.imu() must return Imu with 3-vectors")
    _check_status(uav.status(), "uav", True)
    _check_status(ugv.status(), "ugv", False)
    scan = ugv.scan()
    if scan is not None:
        _require(isinstance(scan, LaserScan), "ugv.scan() must return LaserScan or None")
        _require(scan.ranges.dtype == np.float32 and scan.ranges.ndim == 1,
                 "LaserScan.ranges must be a 1-D float32 array")
        hit = np.isfinite(scan.ranges)
        _require(bool(np.all(scan.ranges[hit] >= scan.range_min - 1e-6)) and
                 bool(np.all(scan.ranges[hit] <= scan.range_max + 1e-6)),
                 "finite LiDAR ranges must lie in [range_min, range_max]")
        _require(scan.angle_increment > 0, "LaserScan.angle_increment must be positive")
    for who, driver in (("uav", uav), ("ugv", ugv)):
        frame = driver.camera()  # "the future": after the clock as read once the frame is here
        _check_frame(frame, who, clock.now())
    if active:
        _check_active(team)


def _check_active(team: RobotTeam) -> None:
    clock, uav, ugv = team.clock, team.uav, team.ugv
    if not uav.status().armed:
        try:
            uav.takeoff(2.0)
        except RefusalError:
            pass
        else:
            raise ConformanceError("takeoff while disarmed must be refused (RefusalError)")
    uav.arm()
    _require(uav.status().armed, "arm() must arm a landed UAV")
    start = uav.odometry().pose.z
    uav.takeoff(start + 2.0)
    clock.sleep(6.0)
    z = uav.odometry().pose.z
    _require(abs(z - (start + 2.0)) < 0.3, f"takeoff(+2 m) reached {z - start:.2f} m after 6 s")
    _require(uav.status().mode is FlightMode.FLYING, "a UAV at its takeoff altitude is FLYING")
    uav.land()
    clock.sleep(8.0)
    status = uav.status()
    _require(status.mode is FlightMode.LANDED and not status.armed,
             "land() must end LANDED and disarmed")
    before = ugv.odometry().pose
    ugv.cmd_vel(0.3, 0.0)
    clock.sleep(1.0)
    ugv.stop()
    clock.sleep(1.0)
    after = ugv.odometry().pose
    moved = math.hypot(after.x - before.x, after.y - before.y)
    _require(0.05 < moved < 0.6 or ugv.status().collision,
             f"cmd_vel(0.3, 0) for 1 s moved the UGV {moved:.2f} m")
