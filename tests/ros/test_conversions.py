"""Frames and messages, converted both ways (multibot/ros/conversions.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from multibot.robots.camera import rotation_world_body
from multibot.robots.interface import CameraInfo, LaserScan, Odometry, Pose, Twist
from multibot.ros import conversions as conv

ENU_TO_NED = np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1.0]])
FLU_TO_FRD = np.diag([1.0, -1.0, -1.0])
ANGLES = [(0.0, 0.0, 0.0), (0.1, 0.2, 0.3), (-0.3, 0.25, 2.5), (0.05, -0.4, -3.0)]


def test_vectors_enu_ned_and_flu_frd_round_trip_and_point_the_right_way():
    assert conv.enu_to_ned(1.0, 2.0, 3.0) == (2.0, 1.0, -3.0)  # north = y, east = x, down = -z
    assert conv.ned_to_enu(*conv.enu_to_ned(1.0, 2.0, 3.0)) == (1.0, 2.0, 3.0)
    assert conv.flu_to_frd(1.0, 2.0, 3.0) == (1.0, -2.0, -3.0)
    assert conv.frd_to_flu(*conv.flu_to_frd(1.0, 2.0, 3.0)) == (1.0, 2.0, 3.0)


@pytest.mark.parametrize("yaw_enu, yaw_ned", [(0.0, math.pi / 2), (math.pi / 2, 0.0),
                                              (math.pi, -math.pi / 2), (-math.pi / 2, -math.pi)])
def test_yaw_east_is_ned_ninety_degrees_and_north_is_zero(yaw_enu, yaw_ned):
    assert math.isclose(conv.wrap(conv.yaw_enu_to_ned(yaw_enu) - yaw_ned), 0.0, abs_tol=1e-12)
    assert math.isclose(conv.wrap(conv.yaw_ned_to_enu(yaw_ned) - yaw_enu), 0.0, abs_tol=1e-12)


@pytest.mark.parametrize("angles", ANGLES)
def test_euler_conversion_is_the_same_rotation_seen_in_ned_frd(angles):
    """R_ned_frd = T R_enu_flu F, both ways."""
    r_enu = rotation_world_body(Pose(0, 0, 0, *angles))
    ned = conv.euler_enu_to_ned(*angles)
    assert np.allclose(ENU_TO_NED @ r_enu @ FLU_TO_FRD, rotation_world_body(Pose(0, 0, 0, *ned)))
    back = conv.euler_ned_to_enu(*ned)
    assert np.allclose(rotation_world_body(Pose(0, 0, 0, *back)), r_enu)


@pytest.mark.parametrize("angles", ANGLES)
def test_quaternions_round_trip(angles):
    q = conv.quaternion_from_euler(*angles)
    assert math.isclose(sum(v * v for v in q), 1.0)
    back = conv.euler_from_quaternion(*q)
    assert np.allclose(rotation_world_body(Pose(0, 0, 0, *back)),
                       rotation_world_body(Pose(0, 0, 0, *angles)))


def test_global_positions_round_trip_on_the_tangent_plane():
    geo = conv.GeoOrigin()
    lat, lon, alt = geo.to_global(10.0, -20.0, 5.0)
    assert lat < geo.lat and lon > geo.lon and alt == geo.alt + 5.0  # south and east
    assert np.allclose(geo.to_local(lat, lon, alt), (10.0, -20.0, 5.0), atol=1e-6)


rclpy = pytest.importorskip("rclpy")


def test_odometry_to_ros_and_back_with_an_odom_frame_offset():
    odo = Odometry(12.25, Pose(1.0, -2.0, 0.0, 0.0, 0.0, 0.7), Twist(0.4, 0.0, 0.0, -0.2))
    msg = conv.odometry_to_ros(odo, "ugv/odom", "ugv/base_link")
    assert (msg.header.frame_id, msg.child_frame_id) == ("ugv/odom", "ugv/base_link")
    assert msg.header.stamp.sec == 12 and msg.header.stamp.nanosec == 250_000_000
    back = conv.odometry_from_ros(msg)
    assert back.stamp == 12.25 and np.allclose(
        (back.pose.x, back.pose.y, back.pose.yaw, back.twist.vx, back.twist.wz),
        (1.0, -2.0, 0.7, 0.4, -0.2))
    # odom frame at (5, 5) turned by 90 degrees in the arena: (1, -2) -> (7, 6)
    moved = conv.odometry_from_ros(msg, Pose(5.0, 5.0, yaw=math.pi / 2))
    assert np.allclose((moved.pose.x, moved.pose.y, moved.pose.yaw),
                       (7.0, 6.0, conv.wrap(0.7 + math.pi / 2)))


def test_twist_and_scan_round_trip_with_no_return_as_inf():
    assert conv.twist_from_ros(conv.twist_to_ros(0.5, -0.3)) == (0.5, -0.3)
    ranges = np.array([1.0, 5.0, 13.0, np.inf], np.float32)  # 13 > range_max: nothing hit
    scan = LaserScan(3.5, -math.pi, 0.01, 0.1, 12.0, ranges)
    msg = conv.scan_to_ros(scan, "ugv/laser")
    assert math.isinf(msg.ranges[2]) and msg.angle_max == pytest.approx(-math.pi + 0.03)
    back = conv.scan_from_ros(msg)
    assert back.ranges.dtype == np.float32 and not back.ranges.flags.writeable
    assert back.ranges[:2].tolist() == [1.0, 5.0] and np.isinf(back.ranges[2:]).all()
    assert (back.stamp, back.angle_min, back.range_max) == (3.5, pytest.approx(-math.pi), 12.0)


def test_images_and_camera_info_round_trip():
    rng = np.random.default_rng(0)
    img = rng.integers(0, 255, (48, 64, 3), dtype=np.uint8)
    msg = conv.image_to_ros(img, 2.0, "uav/camera_optical")
    assert (msg.encoding, msg.step, msg.width, msg.height) == ("bgr8", 192, 64, 48)
    back = conv.image_from_ros(msg)
    assert np.array_equal(back, img) and not back.flags.writeable
    msg.encoding, msg.data = "rgb8", conv.image_to_ros(img[:, :, ::-1], 2.0, "x").data
    assert np.array_equal(conv.image_from_ros(msg), img)
    msg.encoding = "yuv422"
    with pytest.raises(ValueError, match="encoding"):
        conv.image_from_ros(msg)
    info = CameraInfo(640, 480, 320.0, 321.0, 319.5, 239.5, (0, -1, 0, -1, 0, 0, 0, 0, -1),
                      (0.1, 0.0, -0.05))
    ros_info = conv.camera_info_to_ros(info, 2.0, "uav/camera_optical")
    assert list(ros_info.k) == [320.0, 0.0, 319.5, 0.0, 321.0, 239.5, 0.0, 0.0, 1.0]
    assert conv.camera_info_from_ros(ros_info, info.rotation_body, info.offset_body) == info
