"""The robot side's ROS 2 plumbing: one rclpy context, node and executor thread per backend;
``RosClock`` (the seam's Clock on /clock); ``Link`` (a watchdog on one robot's messages);
``LazyCamera`` (a camera subscribed to only while read, so the far side renders only then).

Nothing here reads the wall clock for the robot layer: ``RosClock.now()`` is /clock (sim time)
or, with ``use_sim_time: false``, the host's monotonic clock. Wall time is used only by the
watchdogs, which must notice a silent robot whatever its clock does.
"""

from __future__ import annotations

import math
import threading
import time
from collections import deque
from collections.abc import Callable
from typing import Any

from multibot.domain.errors import RobotLostError
from multibot.robots.interface import CameraImage, Clock, Pose
from multibot.ros import conversions as conv
from multibot.ros import local_discovery_defaults
from multibot.ros.config import CameraSettings, QosName, Ros2Settings


def qos(name: QosName, depth: int = 10) -> Any:
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

    if name == "sensor_data":
        return qos_profile_sensor_data
    return QoSProfile(depth=depth, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.RELIABLE)


class RosRuntime:
    """An rclpy context of its own, a node in it and a thread spinning its executor."""

    def __init__(self, node_name: str) -> None:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions

        local_discovery_defaults()
        self._rclpy = rclpy
        self.context = rclpy.Context()
        rclpy.init(context=self.context, signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node(node_name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        # The executor's heartbeat: the watchdogs judge silence as of the time it last read its
        # queues, so a process too busy to run this thread (GIL, load) is not a lost robot.
        self.heartbeat = Heartbeat()
        self._beat_timer = self.node.create_timer(HEARTBEAT_PERIOD, self.heartbeat.beat)
        self._thread = threading.Thread(target=self._spin, name="ros-spin", daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        try:
            self.executor.spin()
        except Exception:  # noqa: BLE001 - the context was shut down under the executor
            pass

    def close(self) -> None:
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        if self.context.ok():
            self._rclpy.shutdown(context=self.context)
        self._thread.join(timeout=2.0)


HEARTBEAT_PERIOD = 0.05  # [s wall] of the executor's heartbeat timer
STALLED_READER = 5.0  # [s wall] a reader silent this long is itself broken: judge as of now


class Heartbeat:
    """The loop of a thread that reads messages (an executor, a MAVLink receiver) beats once per
    turn; ``read_until`` is a time by which it had taken every message that had arrived."""

    def __init__(self) -> None:
        now = time.monotonic()
        self._beats = (now, now)

    def beat(self) -> None:
        self._beats = (self._beats[1], time.monotonic())

    def read_until(self) -> float:
        """[monotonic s] the older of the last two beats: between them the reader waited on its
        queue, so whatever had arrived by the first was taken."""
        return self._beats[0]


class Link:
    """Watchdog over one robot's messages (wall time): present while they keep coming."""

    def __init__(self, robot: str, source: str, timeout: float,
                 read_until: Callable[[], float] | None = None) -> None:
        self.robot, self.source, self.timeout = robot, source, timeout
        self._read_until = read_until  # when the thread that feeds the link last read (or None)
        self._last: float | None = None
        self._reported = False
        self.losses = 0

    def touch(self) -> None:
        self._last = time.monotonic()
        self._reported = False

    def age(self) -> float:
        """Seconds of silence, as of the last time the feeding thread read its messages (unless
        that thread itself has not run for ``STALLED_READER`` s: then as of now)."""
        if self._last is None:
            return float("inf")
        now = time.monotonic()
        if self._read_until is not None:
            read = self._read_until()
            if now - read < STALLED_READER:
                now = min(now, max(read, self._last))
        return now - self._last

    @property
    def seen(self) -> bool:
        return self._last is not None

    def present(self) -> bool:
        return self.age() < self.timeout

    def why_absent(self) -> str:
        if self._last is None:
            return f"the {self.robot.upper()} is not connected (nothing on {self.source} yet)"
        return (f"the {self.robot.upper()} is not connected "
                f"(no {self.source} for {self.age():.1f} s)")

    def require(self) -> None:
        """Refuse (``RobotLostError``) a command to a robot that is not there."""
        if not self.present():
            raise RobotLostError(self.why_absent())

    def newly_lost(self) -> str | None:
        """Once per loss: the reason, if the robot was present and has gone silent."""
        if self._last is None or self._reported or self.present():
            return None
        self._reported = True
        self.losses += 1
        return f"{self.robot.upper()} lost: no {self.source} for {self.age():.2f} s"


class RosClock(Clock):
    """Time on /clock (``use_sim_time``) or the host's monotonic clock; ``sleep`` fails with
    ``RobotLostError`` when the clock stops or a robot falls silent, so nothing waits forever."""

    def __init__(self, runtime: RosRuntime, settings: Ros2Settings,
                 health: Callable[[], str | None] = lambda: None) -> None:
        from rosgraph_msgs.msg import Clock as ClockMsg

        self._sim = settings.use_sim_time
        self._health = health
        self._cond = threading.Condition()
        self._t: float | None = None
        self._t0 = time.monotonic()
        self.link = Link("simulator", settings.clock_topic, settings.watchdog,
                         runtime.heartbeat.read_until)
        if self._sim:
            runtime.node.create_subscription(ClockMsg, settings.clock_topic, self._on_clock,
                                             qos("reliable", 10))

    def _on_clock(self, msg: Any) -> None:
        t = conv.stamp_from_ros(msg.clock)
        with self._cond:
            if self._t is None or t >= self._t:
                self._t = t
            self.link.touch()
            self._cond.notify_all()

    @property
    def ticking(self) -> bool:
        return not self._sim or (self._t is not None and self.link.present())

    def now(self) -> float:
        if not self._sim:
            return time.monotonic() - self._t0
        if self._t is None:
            raise RobotLostError(self.link.why_absent())
        return self._t

    def sleep(self, duration: float) -> None:
        target = self.now() + max(0.0, duration)
        if not self._sim:
            time.sleep(max(0.0, duration))
            self._check()
            return
        with self._cond:
            while self._t is not None and self._t < target - 1e-9:
                self._cond.wait(0.05)
                self._check()
        self._check()

    def _check(self) -> None:
        if self._sim and not self.link.present():
            raise RobotLostError(f"the robots' clock stopped (no {self.link.source} for "
                                 f"{self.link.age():.2f} s)")
        reason = self._health()
        if reason is not None:
            raise RobotLostError(reason)


class LazyCamera:
    """A camera topic subscribed to on the first read and dropped after ``idle_unsubscribe``
    seconds without one (Gazebo renders only subscribed cameras; so does our simulator)."""

    def __init__(self, runtime: RosRuntime, settings: CameraSettings,
                 history: PoseHistory, clamp: Callable[[float], float]) -> None:
        self._runtime, self._settings = runtime, settings
        self._pose_at, self._newest, self._clamp = history.at, history.newest, clamp
        self._lock = threading.Lock()
        self._subs: list[Any] = []
        self._image: Any = None
        self._info: Any = None
        self._frame: CameraImage | None = None
        self._last_read = 0.0
        self._timer: threading.Timer | None = None

    def latest(self) -> CameraImage | None:
        with self._lock:
            self._last_read = time.monotonic()
            if not self._subs:
                self._subscribe()
            image, info = self._image, self._info
            if image is None or info is None:
                return None
            stamp = conv.stamp_from_ros(image.header.stamp)
            if self._frame is not None and self._frame.stamp == stamp:
                return self._frame
            if self._newest() < stamp:  # the pose at the frame's time has not arrived yet
                return self._frame
        s = self._settings
        frame = CameraImage(self._clamp(stamp), conv.image_from_ros(image),
                            conv.camera_info_from_ros(info, s.rotation_body, s.offset_body),
                            self._pose_at(stamp))
        with self._lock:
            self._frame = frame
        return frame

    def _subscribe(self) -> None:
        from sensor_msgs.msg import CameraInfo, Image

        node, s = self._runtime.node, self._settings
        self._subs = [node.create_subscription(Image, s.image, self._on_image, qos(s.qos, 1)),
                      node.create_subscription(CameraInfo, s.info, self._on_info, qos(s.qos, 1))]
        self._arm_timer()

    def _arm_timer(self) -> None:
        self._timer = threading.Timer(self._settings.idle_unsubscribe / 2, self._idle)
        self._timer.daemon = True
        self._timer.start()

    def _idle(self) -> None:
        with self._lock:
            if not self._subs:
                return
            if time.monotonic() - self._last_read < self._settings.idle_unsubscribe:
                self._arm_timer()
                return
            subs, self._subs = self._subs, []
            self._image = self._info = None
            self._frame = None
        for sub in subs:
            self._runtime.node.destroy_subscription(sub)

    def _on_image(self, msg: Any) -> None:
        self._image = msg

    def _on_info(self, msg: Any) -> None:
        self._info = msg

    def close(self) -> None:
        if self._timer is not None:
            self._timer.cancel()


class PoseHistory:
    """The last few seconds of a robot's estimated poses, to tell where it was when a camera
    frame was taken (the frame's stamp), interpolated linearly (yaw on the circle)."""

    def __init__(self, seconds: float = 3.0) -> None:
        self._items: deque[tuple[float, Pose]] = deque()
        self._seconds = seconds
        self._lock = threading.Lock()

    def add(self, stamp: float, pose: Pose) -> None:
        with self._lock:
            if self._items and stamp <= self._items[-1][0]:
                if stamp == self._items[-1][0]:
                    self._items[-1] = (stamp, pose)  # a better pose for the same time
                    return
                self._items.clear()  # time went backwards: the far side restarted
            self._items.append((stamp, pose))
            while self._items and self._items[0][0] < stamp - self._seconds:
                self._items.popleft()

    def newest(self) -> float:
        """The stamp of the latest pose [s] (-inf before the first)."""
        with self._lock:
            return self._items[-1][0] if self._items else -math.inf

    def at(self, stamp: float) -> Pose:
        with self._lock:
            items = list(self._items)
        if not items:
            return Pose(0.0, 0.0)
        if stamp <= items[0][0]:
            return items[0][1]
        for (t0, a), (t1, b) in zip(items, items[1:], strict=False):
            if t0 <= stamp <= t1:
                k = 0.0 if t1 == t0 else (stamp - t0) / (t1 - t0)

                def mix(va: float, vb: float, k: float = k) -> float:
                    return va + k * (vb - va)

                return Pose(mix(a.x, b.x), mix(a.y, b.y), mix(a.z, b.z), mix(a.roll, b.roll),
                            mix(a.pitch, b.pitch), conv.wrap(a.yaw + k * conv.wrap(b.yaw - a.yaw)))
        return items[-1][1]
