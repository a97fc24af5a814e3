"""``--record FILE.mcap``: every ROS 2 topic of the team and the mission events as a standard
rosbag2 bag (MCAP storage, version 9), written with ``rosbags`` (no rosbag2 wheels exist).

The bag is the directory ``FILE`` (``metadata.yaml`` + ``FILE.mcap``), as ``ros2 bag record -o
FILE -s mcap`` makes it; ``ros2 bag info FILE`` and rosbags' ``AnyReader`` open it. Topics are
found as they appear and recorded raw (serialized CDR, as they came); timestamps are the robots'
clock. Added: ``/multibot/events`` (std_msgs/String, one JSON object per mission event) and
``/uav/pose`` (geometry_msgs/PoseStamped, the UAV's MAVLink state estimate in the arena frame at
10 Hz; in a fleet ``/uav1/pose``, ``/uav2/pose``, ...). Left out: camera images
(sensor_msgs/Image, ~0.9 MB a frame; subscribing would also make the robots stream them all the
time); their ``camera_info`` is recorded.
"""

from __future__ import annotations

import importlib
import json
import threading
from pathlib import Path
from typing import Any

from multibot.ros import conversions as conv
from multibot.ros.node import RosRuntime

EXCLUDED_TYPES = {"sensor_msgs/msg/Image"}
EVENTS_TOPIC = "/multibot/events"


def bag_directory(path: str | Path) -> Path:
    p = Path(path)
    return p.with_suffix("") if p.suffix == ".mcap" else p


def _message_class(type_name: str) -> Any:
    package, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)


class Recorder:
    """Subscribes to every topic it sees (raw) and writes them to the bag until ``close``."""

    def __init__(self, runtime: RosRuntime, path: str | Path, *,
                 uav_odometry: dict[str, Any] | None = None, now: Any = None) -> None:
        """``uav_odometry``: each UAV's odometry function by robot name (its ``/<name>/pose``)."""
        from rosbags.rosbag2 import StoragePlugin, Writer
        from rosbags.typesys import Stores, get_typestore

        self.path = bag_directory(path)
        self._runtime = runtime
        self._typestore = get_typestore(Stores.ROS2_JAZZY)
        self._writer = Writer(self.path, version=9, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        self._lock = threading.Lock()
        self._connections: dict[str, Any] = {}
        self._subscriptions: list[Any] = []
        self._uav_odometry = {f"/{name}/pose": odometry
                              for name, odometry in (uav_odometry or {}).items()}
        self._now = now
        self._last_stamp = 0
        self.counts: dict[str, int] = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="ros-record", daemon=True)
        self._thread.start()

    # ------------------------------------------------------------------ writing
    def _connection(self, topic: str, type_name: str) -> Any:
        conn = self._connections.get(topic)
        if conn is None:
            conn = self._writer.add_connection(topic, type_name, typestore=self._typestore)
            self._connections[topic] = conn
        return conn

    def _stamp(self) -> int:
        try:
            t = int(self._now() * 1e9) if self._now is not None else self._last_stamp
        except Exception:  # noqa: BLE001 - the clock is gone: keep the last time
            t = self._last_stamp
        self._last_stamp = max(self._last_stamp, t)
        return self._last_stamp

    def _write(self, topic: str, type_name: str, data: bytes) -> None:
        with self._lock:
            if self._stop.is_set():
                return
            self._writer.write(self._connection(topic, type_name), self._stamp(), data)
            self.counts[topic] = self.counts.get(topic, 0) + 1

    def event(self, event: Any, stamp: float | None = None) -> None:
        """One mission event (the dispatcher's ``Event``) on /multibot/events."""
        from rclpy.serialization import serialize_message
        from std_msgs.msg import String

        body = {"kind": str(event.kind), "message": event.message, "robot": event.robot,
                "task": event.task, "data": event.data()}
        if stamp is not None:
            body["time"] = stamp
        msg = String(data=json.dumps(body, default=str))
        self._write(EVENTS_TOPIC, "std_msgs/msg/String", serialize_message(msg))

    # ------------------------------------------------------------------ discovery
    def _run(self) -> None:
        ticks = 0
        while not self._stop.wait(0.1):
            if ticks % 5 == 0:
                self._discover()
            ticks += 1
            for topic, odometry in self._uav_odometry.items():
                self._record_uav_pose(topic, odometry)

    def _discover(self) -> None:
        from rclpy.qos import qos_profile_sensor_data

        node = self._runtime.node
        for topic, types in node.get_topic_names_and_types():
            if topic in self._connections or topic == EVENTS_TOPIC or \
                    topic in self._uav_odometry or \
                    not types or types[0] in EXCLUDED_TYPES or \
                    any(s.topic_name == topic for s in self._subscriptions):
                continue
            type_name = types[0]
            try:
                cls = _message_class(type_name)
            except (ImportError, AttributeError, ValueError):
                continue  # a type this process has no Python messages for

            def callback(data: bytes, topic: str = topic, type_name: str = type_name) -> None:
                self._write(topic, type_name, data)

            self._subscriptions.append(node.create_subscription(
                cls, topic, callback, qos_profile_sensor_data, raw=True))

    def _record_uav_pose(self, topic: str, odometry: Any) -> None:
        from geometry_msgs.msg import PoseStamped
        from rclpy.serialization import serialize_message

        try:
            odo = odometry()
        except Exception:  # noqa: BLE001 - no UAV (yet, or any more): nothing to record
            return
        msg = PoseStamped()
        msg.header.stamp = conv.stamp_to_ros(odo.stamp)
        msg.header.frame_id = "map"
        p = odo.pose
        msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = p.x, p.y, p.z
        o = msg.pose.orientation
        o.x, o.y, o.z, o.w = conv.quaternion_from_euler(p.roll, p.pitch, p.yaw)
        self._write(topic, "geometry_msgs/msg/PoseStamped", serialize_message(msg))

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)
        for sub in self._subscriptions:
            self._runtime.node.destroy_subscription(sub)
        with self._lock:
            self._writer.close()
