"""The simulator's UGV, cameras and clock as ROS 2 topics (what ``ros_gz_bridge`` is to Gazebo).

Published (names as shared/CONTRACT.md; all reliable, so subscribers of either QoS connect),
for each UGV and UAV under its own name (``/ugv/...`` with one UGV, ``/ugv1/...``, ``/ugv2/...``
in a fleet; likewise ``/uav/camera/...``, ``/uav1/camera/...``):

    /clock                     rosgraph_msgs/Clock     every 10 ms of sim time
    /ugv/odom                  nav_msgs/Odometry       50 Hz, frame ugv/odom -> ugv/base_link,
                                                       drifting wheel odometry (REP-105)
    /ugv/scan                  sensor_msgs/LaserScan   each LiDAR tick (10 Hz), frame ugv/laser
    /ugv/bumper                std_msgs/Bool           with odom: touching something now
    /ugv/camera/image_raw      sensor_msgs/Image bgr8  + camera_info, only while subscribed
    /uav/camera/image_raw      sensor_msgs/Image bgr8  + camera_info, only while subscribed

Subscribed: /ugv/cmd_vel (geometry_msgs/Twist, body frame), per UGV. Non-finite commands are
dropped. Stamps are simulated time. ``ugv_up`` switches every UGV's half off and on (a killed
bridge).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Mapping
from typing import Any

from multibot.ros import conversions as conv
from multibot.sim.drivers import sim_team
from multibot.sim.simulator import Simulator

ODOM_RATE = 50.0  # [Hz]
CLOCK_PERIOD = 0.01  # [s]


def _reliable(depth: int) -> Any:
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(depth=depth, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.RELIABLE)


class SimRosBridge:
    """Publishes the world's ROS side from a thread that follows simulated time."""

    def __init__(self, sim: Simulator, node: Any, *, camera_rate: float | None = None) -> None:
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import CameraInfo, Image, LaserScan
        from std_msgs.msg import Bool

        self.sim = sim
        self.node = node
        team = sim_team(sim)
        self._ugvs = team.ugvs()
        self.ugv_up = threading.Event()
        self.ugv_up.set()
        self._stop = threading.Event()
        self._threads: list[threading.Thread] = []
        self.commands = 0  # cmd_vel messages applied, all UGVs together
        self.last_command: tuple[float, float] | None = None
        self._clock = node.create_publisher(Clock, "/clock", _reliable(10))
        self._ugv_pubs = {
            name: (node.create_publisher(Odometry, f"/{name}/odom", _reliable(10)),
                   node.create_publisher(LaserScan, f"/{name}/scan", _reliable(5)),
                   node.create_publisher(Bool, f"/{name}/bumper", _reliable(10)))
            for name in self._ugvs}
        cfg = sim.config
        mounts = [("camera", name, cfg.camera_rate) for name in team.uavs()] + \
            [("front", name, cfg.front_camera_rate) for name in self._ugvs]
        self._cameras = {
            (sensor, robot): (
                node.create_publisher(Image, f"/{robot}/camera/image_raw", _reliable(2)),
                node.create_publisher(CameraInfo, f"/{robot}/camera/camera_info", _reliable(2)),
                f"{robot}/camera_optical", 1.0 / (camera_rate or rate))
            for sensor, robot, rate in mounts}
        for name in self._ugvs:
            node.create_subscription(Twist, f"/{name}/cmd_vel",
                                     lambda msg, name=name: self._on_cmd_vel(name, msg),
                                     _reliable(10))
        self._msg_types = (Clock, Bool)

    # ------------------------------------------------------------------ in
    def _on_cmd_vel(self, robot: str, msg: Any) -> None:
        if not self.ugv_up.is_set():
            return
        linear, angular = conv.twist_from_ros(msg)
        if not (math.isfinite(linear) and math.isfinite(angular)):
            self.node.get_logger().warning("cmd_vel with a non-finite value dropped")
            return
        self._ugvs[robot].cmd_vel(linear, angular)
        self.commands += 1
        self.last_command = (linear, angular)

    # ------------------------------------------------------------------ out
    def start(self) -> None:
        for sensor, robot in self._cameras:  # the first frame builds the floor texture
            self.sim.camera_frame(sensor, robot)  # (not while serving)
        self._threads = [threading.Thread(target=self._run_state, name="sim-ros", daemon=True),
                         threading.Thread(target=self._run_cameras, name="sim-ros-cameras",
                                          daemon=True)]
        for thread in self._threads:
            thread.start()

    def close(self) -> None:
        self._stop.set()
        for thread in self._threads:
            thread.join(timeout=2.0)

    def _wait(self, due: Mapping[Any, float]) -> None:
        wait = min(due.values()) - self.sim.time
        if wait > 0:
            self.sim.sleep(wait)

    def _run_state(self) -> None:
        """/clock, odometry, bumper and scans: small messages, never behind a camera frame."""
        clock_cls, bool_cls = self._msg_types
        sim = self.sim
        due = {"clock": 0.0, "odom": 0.0}
        last_scan: dict[str, float] = {}
        was_up = True
        while not self._stop.is_set():
            now = sim.time
            if now >= due["clock"]:
                msg = clock_cls()
                msg.clock = conv.stamp_to_ros(now)
                self._clock.publish(msg)
                due["clock"] = now + CLOCK_PERIOD
            up = self.ugv_up.is_set()
            if was_up and not up:
                for ugv in self._ugvs.values():
                    ugv.stop()  # the bridge is gone: the robot's own driver times out
            was_up = up
            if up and now >= due["odom"]:
                due["odom"] = now + 1.0 / ODOM_RATE
                for name, ugv in self._ugvs.items():
                    odom_pub, scan_pub, bumper_pub = self._ugv_pubs[name]
                    odom_pub.publish(conv.odometry_to_ros(ugv.odometry(), f"{name}/odom",
                                                          f"{name}/base_link"))
                    bumper = bool_cls()
                    bumper.data = bool(ugv.status().collision)
                    bumper_pub.publish(bumper)
                    scan = ugv.scan()
                    if scan is not None and scan.stamp > last_scan.get(name, -1.0):
                        last_scan[name] = scan.stamp
                        scan_pub.publish(conv.scan_to_ros(scan, f"{name}/laser"))
            self._wait(due)

    def _run_cameras(self) -> None:
        sim = self.sim
        due = dict.fromkeys(self._cameras, 0.0)
        while not self._stop.is_set():
            now = sim.time
            for key, (image_pub, info_pub, frame_id, period) in self._cameras.items():
                if now < due[key]:
                    continue
                due[key] = now + period
                if (key[0] == "front" and not self.ugv_up.is_set()) or (
                        image_pub.get_subscription_count() == 0
                        and info_pub.get_subscription_count() == 0):
                    continue  # as Gazebo: no subscriber, no rendering
                frame = sim.camera_frame(*key)
                image_pub.publish(conv.image_to_ros(frame.image, frame.stamp, frame_id))
                info_pub.publish(conv.camera_info_to_ros(frame.info, frame.stamp, frame_id))
            self._wait(due)
