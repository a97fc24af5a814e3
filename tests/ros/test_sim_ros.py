"""The simulator's ROS 2 side seen by a plain rclpy node that is not the project's."""

from __future__ import annotations

import math
import threading

import pytest

from tests.ros.conftest import SimServer, wait_for

rclpy = pytest.importorskip("rclpy")
pytestmark = pytest.mark.netns


@pytest.fixture(scope="module")
def served():
    server = SimServer(serve="ros2", rtf=4.0)
    yield server
    server.stop()


@pytest.fixture
def node():
    from rclpy.executors import SingleThreadedExecutor

    context = rclpy.Context()
    rclpy.init(context=context)
    n = rclpy.create_node("foreign_test_node", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(n)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    yield n
    executor.shutdown(timeout_sec=1.0)
    n.destroy_node()
    rclpy.shutdown(context=context)


def test_cmd_vel_moves_the_ugv_in_its_odometry_and_scans_arrive(served, node):
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import Odometry
    from rclpy.qos import qos_profile_sensor_data
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import LaserScan

    odoms, scans, clocks = [], [], []
    node.create_subscription(Odometry, "/ugv/odom", odoms.append, 10)
    node.create_subscription(LaserScan, "/ugv/scan", scans.append, qos_profile_sensor_data)
    node.create_subscription(Clock, "/clock", clocks.append, 10)
    pub = node.create_publisher(Twist, "/ugv/cmd_vel", 10)
    assert wait_for(lambda: odoms and scans and clocks, 10.0)
    start = odoms[-1]
    assert start.header.frame_id == "ugv/odom" and start.child_frame_id == "ugv/base_link"
    scan = scans[-1]
    assert scan.header.frame_id == "ugv/laser" and len(scan.ranges) > 100
    assert all(r >= scan.range_min for r in scan.ranges if math.isfinite(r))
    twist = Twist()
    twist.linear.x = 0.4

    def moved():
        pub.publish(twist)
        p, q = odoms[-1].pose.pose.position, start.pose.pose.position
        return math.hypot(p.x - q.x, p.y - q.y) > 0.3

    assert wait_for(moved, 10.0, period=0.05)
    assert odoms[-1].twist.twist.linear.x > 0.2  # body-frame forward speed (REP-103)
    pub.publish(Twist())
    assert wait_for(lambda: abs(odoms[-1].twist.twist.linear.x) < 0.02, 5.0)
    t = [c.clock.sec + c.clock.nanosec * 1e-9 for c in clocks[-20:]]
    assert t == sorted(t) and t[-1] > t[0]


def test_the_uav_camera_streams_while_subscribed(served, node):
    from sensor_msgs.msg import CameraInfo, Image

    images, infos = [], []
    sub = node.create_subscription(Image, "/uav/camera/image_raw", images.append, 1)
    node.create_subscription(CameraInfo, "/uav/camera/camera_info", infos.append, 1)
    assert wait_for(lambda: len(images) >= 3 and infos, 10.0)
    img, info = images[-1], infos[-1]
    assert (img.width, img.height, img.encoding) == (640, 480, "bgr8")
    assert img.step == 640 * 3 and len(img.data) == 640 * 480 * 3
    assert info.k[0] > 0 and info.header.frame_id == "uav/camera_optical"
    node.destroy_subscription(sub)
