"""Every frame and message conversion between the seam and ROS 2 / MAVLink, in one place
(STYLE.md §13, as pyrobosim's ``ros_conversions.py``).

Frames. The arena frame is ENU (x east, y north, z up; REP-103), body frames FLU (x forward,
y left, z up). MAVLink / PX4 speak NED (x north, y east, z down) and FRD bodies. Yaw: ENU yaw is
counter-clockwise from east, NED yaw clockwise from north, so ``yaw_ned = pi/2 - yaw_enu``; roll
is the same in both and pitch changes sign (FLU's y axis points left, FRD's right: a nose-down
pitch is positive in FLU, negative in FRD). Global positions use a local tangent plane at a
reference point (accurate to millimetres over an arena).

ROS messages are imported lazily per function so the frame helpers work without ROS installed.
"""

from __future__ import annotations

import array
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from multibot.domain.angles import wrap_angle
from multibot.robots.interface import CameraInfo, LaserScan, Odometry, Pose, Twist

EARTH_RADIUS = 6_378_137.0  # [m] WGS-84 equatorial


wrap = wrap_angle  # an angle [rad] in (-pi, pi]


# --------------------------------------------------------------------------- ENU <-> NED
def enu_to_ned(x: float, y: float, z: float) -> tuple[float, float, float]:
    """A vector in ENU -> the same vector in NED (the map is its own inverse)."""
    return y, x, -z


def ned_to_enu(n: float, e: float, d: float) -> tuple[float, float, float]:
    return e, n, -d


def flu_to_frd(x: float, y: float, z: float) -> tuple[float, float, float]:
    """A body vector (or body rates) in FLU -> FRD (its own inverse)."""
    return x, -y, -z


def frd_to_flu(x: float, y: float, z: float) -> tuple[float, float, float]:
    return x, -y, -z


def yaw_enu_to_ned(yaw: float) -> float:
    return wrap(math.pi / 2 - yaw)


def yaw_ned_to_enu(yaw: float) -> float:
    return wrap(math.pi / 2 - yaw)


def euler_enu_to_ned(roll: float, pitch: float, yaw: float) -> tuple[float, float, float]:
    """Z-Y-X Euler angles of an FLU body in ENU -> those of the FRD body in NED [rad]."""
    return roll, -pitch, yaw_enu_to_ned(yaw)


def euler_ned_to_enu(roll: float, pitch: float, yaw: float) -> tuple[float, float, float]:
    return roll, -pitch, yaw_ned_to_enu(yaw)


# --------------------------------------------------------------------------- quaternions
def quaternion_from_euler(roll: float, pitch: float, yaw: float) -> tuple[float, float, float,
                                                                            float]:
    """Z-Y-X Euler angles [rad] -> quaternion (x, y, z, w), as ROS orders it."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


def euler_from_quaternion(x: float, y: float, z: float, w: float) -> tuple[float, float, float]:
    """Quaternion (x, y, z, w) -> Z-Y-X Euler angles (roll, pitch, yaw) [rad]."""
    n = math.sqrt(x * x + y * y + z * z + w * w) or 1.0
    x, y, z, w = x / n, y / n, z / n, w / n
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


# --------------------------------------------------------------------------- global positions
@dataclass(frozen=True)
class GeoOrigin:
    """Where the arena's origin is on Earth (default: PX4 SITL's home, Zurich)."""

    lat: float = 47.397742  # [deg]
    lon: float = 8.545594  # [deg]
    alt: float = 488.0  # [m] AMSL

    def to_global(self, x: float, y: float, z: float) -> tuple[float, float, float]:
        """Arena ENU [m] -> latitude, longitude [deg], altitude AMSL [m] (tangent plane)."""
        lat = self.lat + math.degrees(y / EARTH_RADIUS)
        lon = self.lon + math.degrees(x / (EARTH_RADIUS * math.cos(math.radians(self.lat))))
        return lat, lon, self.alt + z

    def to_local(self, lat: float, lon: float, alt: float) -> tuple[float, float, float]:
        x = math.radians(lon - self.lon) * EARTH_RADIUS * math.cos(math.radians(self.lat))
        y = math.radians(lat - self.lat) * EARTH_RADIUS
        return x, y, alt - self.alt


PX4_HOME = GeoOrigin()


# --------------------------------------------------------------------------- time
def stamp_to_ros(t: float) -> Any:
    from builtin_interfaces.msg import Time

    sec = math.floor(t)
    return Time(sec=int(sec), nanosec=min(999_999_999, int(round((t - sec) * 1e9))))


def stamp_from_ros(stamp: Any) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


# --------------------------------------------------------------------------- messages
def twist_to_ros(linear: float, angular: float) -> Any:
    """A body-frame velocity command -> geometry_msgs/Twist (REP-103: x forward, z up)."""
    from geometry_msgs.msg import Twist as RosTwist

    msg = RosTwist()
    msg.linear.x, msg.angular.z = float(linear), float(angular)
    return msg


def twist_from_ros(msg: Any) -> tuple[float, float]:
    """geometry_msgs/Twist -> (linear [m/s], angular [rad/s]) for a differential drive."""
    return float(msg.linear.x), float(msg.angular.z)


def odometry_to_ros(odo: Odometry, frame_id: str, child_frame_id: str) -> Any:
    """The seam's Odometry (pose in the world frame, twist in the body frame, as a UGV's wheel
    odometry) -> nav_msgs/Odometry (pose in ``frame_id``, twist in ``child_frame_id``)."""
    from nav_msgs.msg import Odometry as RosOdometry

    msg = RosOdometry()
    msg.header.stamp = stamp_to_ros(odo.stamp)
    msg.header.frame_id, msg.child_frame_id = frame_id, child_frame_id
    p = odo.pose
    msg.pose.pose.position.x, msg.pose.pose.position.y, msg.pose.pose.position.z = p.x, p.y, p.z
    q = quaternion_from_euler(p.roll, p.pitch, p.yaw)
    o = msg.pose.pose.orientation
    o.x, o.y, o.z, o.w = q
    t = odo.twist
    msg.twist.twist.linear.x, msg.twist.twist.linear.y = t.vx, t.vy
    msg.twist.twist.linear.z, msg.twist.twist.angular.z = t.vz, t.wz
    return msg


ARENA = Pose(0.0, 0.0)


def odometry_from_ros(msg: Any, origin: Pose = ARENA) -> Odometry:
    """nav_msgs/Odometry -> the seam's Odometry in the arena frame; ``origin`` is where the
    odometry frame's origin lies in the arena (x, y, yaw)."""
    p, o = msg.pose.pose.position, msg.pose.pose.orientation
    roll, pitch, yaw = euler_from_quaternion(o.x, o.y, o.z, o.w)
    c, s = math.cos(origin.yaw), math.sin(origin.yaw)
    x, y = origin.x + c * p.x - s * p.y, origin.y + s * p.x + c * p.y
    tw = msg.twist.twist
    return Odometry(stamp_from_ros(msg.header.stamp),
                    Pose(x, y, origin.z + p.z, roll, pitch, wrap(yaw + origin.yaw)),
                    Twist(tw.linear.x, tw.linear.y, tw.linear.z, tw.angular.z))


def scan_to_ros(scan: LaserScan, frame_id: str, scan_time: float = 0.1) -> Any:
    """The seam's LaserScan -> sensor_msgs/LaserScan; no return is +inf (REP-117)."""
    from sensor_msgs.msg import LaserScan as RosScan

    msg = RosScan()
    msg.header.stamp = stamp_to_ros(scan.stamp)
    msg.header.frame_id = frame_id
    n = len(scan.ranges)
    msg.angle_min = float(scan.angle_min)
    msg.angle_increment = float(scan.angle_increment)
    msg.angle_max = float(scan.angle_min + (n - 1) * scan.angle_increment)
    msg.range_min, msg.range_max = float(scan.range_min), float(scan.range_max)
    msg.scan_time = float(scan_time)
    ranges = np.asarray(scan.ranges, np.float32).copy()
    ranges[~(ranges <= scan.range_max)] = np.inf
    msg.ranges = array.array("f", ranges.tobytes())
    return msg


def scan_from_ros(msg: Any) -> LaserScan:
    ranges = np.frombuffer(memoryview(msg.ranges), np.float32).copy() if isinstance(
        msg.ranges, array.array) else np.asarray(msg.ranges, np.float32)
    ranges[~((ranges >= msg.range_min) & (ranges <= msg.range_max))] = np.inf
    ranges.setflags(write=False)
    return LaserScan(stamp_from_ros(msg.header.stamp), float(msg.angle_min),
                     float(msg.angle_increment), float(msg.range_min), float(msg.range_max),
                     ranges)


def image_to_ros(image: np.ndarray, stamp: float, frame_id: str) -> Any:
    """A BGR uint8 (h, w, 3) image -> sensor_msgs/Image ``bgr8``."""
    from sensor_msgs.msg import Image

    msg = Image()
    msg.header.stamp = stamp_to_ros(stamp)
    msg.header.frame_id = frame_id
    msg.height, msg.width = int(image.shape[0]), int(image.shape[1])
    msg.encoding, msg.is_bigendian, msg.step = "bgr8", 0, int(image.shape[1]) * 3
    msg.data = array.array("B", np.ascontiguousarray(image).tobytes())
    return msg


def image_from_ros(msg: Any) -> np.ndarray:
    """sensor_msgs/Image (bgr8, rgb8 or mono8) -> read-only BGR uint8 (h, w, 3)."""
    buf = np.frombuffer(memoryview(msg.data), np.uint8)
    channels = {"bgr8": 3, "rgb8": 3, "mono8": 1}.get(msg.encoding)
    if channels is None:
        raise ValueError(f"image encoding {msg.encoding!r} is not bgr8, rgb8 or mono8")
    rows = buf.reshape(msg.height, msg.step)[:, : msg.width * channels]
    img = rows.reshape(msg.height, msg.width, channels)
    if msg.encoding == "rgb8":
        img = img[:, :, ::-1]
    elif msg.encoding == "mono8":
        img = np.repeat(img, 3, axis=2)
    img = np.ascontiguousarray(img)
    img.setflags(write=False)
    return img


def camera_info_to_ros(info: CameraInfo, stamp: float, frame_id: str) -> Any:
    """The seam's pinhole intrinsics -> sensor_msgs/CameraInfo (plumb_bob, no distortion)."""
    from sensor_msgs.msg import CameraInfo as RosCameraInfo

    msg = RosCameraInfo()
    msg.header.stamp = stamp_to_ros(stamp)
    msg.header.frame_id = frame_id
    msg.width, msg.height = info.width, info.height
    msg.distortion_model = "plumb_bob"
    msg.d = [0.0] * 5
    msg.k = [info.fx, 0.0, info.cx, 0.0, info.fy, info.cy, 0.0, 0.0, 1.0]
    msg.r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    msg.p = [info.fx, 0.0, info.cx, 0.0, 0.0, info.fy, info.cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    return msg


def camera_info_from_ros(msg: Any, rotation_body: tuple[float, ...],
                         offset_body: tuple[float, float, float]) -> CameraInfo:
    """sensor_msgs/CameraInfo + the camera's mounting (from the robot's description) ->
    the seam's CameraInfo."""
    k = msg.k
    return CameraInfo(int(msg.width), int(msg.height), float(k[0]), float(k[4]), float(k[2]),
                      float(k[5]), tuple(float(v) for v in rotation_body),
                      tuple(float(v) for v in offset_body))  # type: ignore[arg-type]
