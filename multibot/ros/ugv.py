"""``RosUgv``: the seam's UGV driver over ROS 2 (any differential drive: our simulator, a
TurtleBot 4, a Clearpath Jackal...).

    out  <ns>/cmd_vel   geometry_msgs/Twist      reliable (linear.x, angular.z; body frame FLU)
    in   <ns>/odom      nav_msgs/Odometry        reliable; its watchdog: is the UGV there
    in   <ns>/scan      sensor_msgs/LaserScan    sensor_data (best effort) unless configured
    in   <ns>/bumper    std_msgs/Bool            optional contact sensor (collision counting)
    in   <ns>/camera/*  sensor_msgs/Image + CameraInfo, subscribed while read

Commands to a UGV whose odometry has gone silent are refused (``RobotLostError``); ``stop``
is always sent. Reads return the latest message (stale while the robot is absent: the clock's
watchdog fails the running task instead).
"""

from __future__ import annotations

import math
import threading
from typing import Any

from multibot.domain.errors import RobotLostError, SafetyError
from multibot.robots.interface import (
    CameraImage,
    LaserScan,
    Odometry,
    Pose,
    RobotStatus,
    UgvDriver,
)
from multibot.ros import conversions as conv
from multibot.ros.config import UgvSettings
from multibot.ros.node import LazyCamera, Link, PoseHistory, RosClock, RosRuntime, qos


class RosUgv(UgvDriver):
    name = "ugv"

    def __init__(self, runtime: RosRuntime, settings: UgvSettings, clock: RosClock,
                 watchdog: float, name: str = "ugv") -> None:
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Odometry as OdometryMsg
        from sensor_msgs.msg import LaserScan as ScanMsg
        from std_msgs.msg import Bool

        self.settings = s = settings
        self.name = name
        self._clock = clock
        self.link = Link(name, s.topic(s.odom), watchdog, runtime.heartbeat.read_until)
        ox, oy, oyaw = s.odom_origin
        self._origin = Pose(ox, oy, 0.0, 0.0, 0.0, oyaw)
        self._lock = threading.Lock()
        self._odom_msg: Any = None
        self._odom: Odometry | None = None
        self._scan_msg: Any = None
        self._scan: LaserScan | None = None
        self._contact = False
        self.collisions = 0
        self.history = PoseHistory()
        node = runtime.node
        self._pub = node.create_publisher(Twist, s.topic(s.cmd_vel), qos("reliable", 10))
        node.create_subscription(OdometryMsg, s.topic(s.odom), self._on_odom,
                                 qos("reliable", 10))
        node.create_subscription(ScanMsg, s.topic(s.scan), self._on_scan, qos(s.scan_qos, 5))
        if s.bumper:
            node.create_subscription(Bool, s.topic(s.bumper), self._on_bumper,
                                     qos("reliable", 10))
        self._camera = None if s.camera is None else LazyCamera(
            runtime, s.camera.model_copy(update={"image": s.topic(s.camera.image),
                                                 "info": s.topic(s.camera.info)}),
            self.history, self._clamp)

    # ------------------------------------------------------------------ in
    def _on_odom(self, msg: Any) -> None:
        odo = conv.odometry_from_ros(msg, self._origin)
        self.history.add(odo.stamp, odo.pose)
        with self._lock:
            self._odom_msg, self._odom = msg, None
        self.link.touch()

    def _on_scan(self, msg: Any) -> None:
        with self._lock:
            self._scan_msg, self._scan = msg, None

    def _on_bumper(self, msg: Any) -> None:
        if msg.data and not self._contact:
            self.collisions += 1
        self._contact = bool(msg.data)

    def _clamp(self, stamp: float) -> float:
        """A message may arrive before the /clock tick sent ahead of it: never in the future."""
        try:
            return min(stamp, self._clock.now())
        except RobotLostError:
            return stamp

    # ------------------------------------------------------------------ seam
    def cmd_vel(self, linear: float, angular: float) -> None:
        for v in (linear, angular):
            if not isinstance(v, int | float) or isinstance(v, bool) or not math.isfinite(v):
                raise SafetyError(f"setpoint {v!r} is not a finite number")
        self.link.require()
        vmax = self.settings.speed_max
        self._pub.publish(conv.twist_to_ros(max(-vmax, min(vmax, float(linear))),
                                            float(angular)))

    def stop(self) -> None:
        self._pub.publish(conv.twist_to_ros(0.0, 0.0))

    def odometry(self) -> Odometry:
        with self._lock:
            if self._odom is None:
                if self._odom_msg is None:
                    raise RobotLostError(self.link.why_absent())
                odo = conv.odometry_from_ros(self._odom_msg, self._origin)
                self._odom = odo
            odo = self._odom
        stamp = self._clamp(odo.stamp)
        return odo if stamp == odo.stamp else Odometry(stamp, odo.pose, odo.twist)

    def scan(self) -> LaserScan | None:
        with self._lock:
            if self._scan is None and self._scan_msg is not None:
                self._scan = conv.scan_from_ros(self._scan_msg)
            scan = self._scan
        if scan is None:
            return None
        stamp = self._clamp(scan.stamp)
        return scan if stamp == scan.stamp else LaserScan(
            stamp, scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max,
            scan.ranges)

    def status(self) -> RobotStatus:
        odo = self._odom_msg
        speed = 0.0 if odo is None else float(odo.twist.twist.linear.x)
        return RobotStatus(self._clamp(self._clock.now()), armed=True, mode=None,
                           collision=self._contact, collisions=self.collisions,
                           extra={"speed": speed, "link_age": min(self.link.age(), 1e9)})

    def camera(self) -> CameraImage | None:
        return None if self._camera is None else self._camera.latest()

    def close(self) -> None:
        if self._camera is not None:
            self._camera.close()
