"""The camera model: projection, back-projection to the floor, the body rotation."""

import math

import numpy as np
import pytest

from multibot.robots.camera import (
    default_camera_info,
    front_camera_info,
    pixel_to_floor,
    pixels_to_plane,
    plane_homography,
    project,
    rotation_world_body,
)
from multibot.robots.interface import Pose

POSES = [Pose(0.0, 0.0, 5.0), Pose(2.0, -3.0, 7.5, 0.08, -0.05, 1.2),
         Pose(-6.0, 4.0, 2.5, -0.12, 0.1, -2.7)]


@pytest.mark.parametrize("pose", POSES)
def test_floor_point_round_trip_through_projection(pose):
    info = default_camera_info()
    rng = np.random.default_rng(3)
    pts = np.column_stack([pose.x + rng.uniform(-3, 3, 20), pose.y + rng.uniform(-2, 2, 20),
                           np.zeros(20)])
    uv, depth = project(pts, info, pose)
    assert (depth > 0).all()
    for (u, v), p in zip(uv, pts, strict=True):
        x, y = pixel_to_floor(u, v, info, pose)
        assert math.hypot(x - p[0], y - p[1]) < 1e-6


@pytest.mark.parametrize("pose", POSES)
def test_body_rotation_is_z_y_x_euler(pose):
    cr, sr = math.cos(pose.roll), math.sin(pose.roll)
    cp, sp = math.cos(pose.pitch), math.sin(pose.pitch)
    cy, sy = math.cos(pose.yaw), math.sin(pose.yaw)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    np.testing.assert_allclose(rotation_world_body(pose), rz @ ry @ rx, atol=1e-12)


def test_image_centre_of_level_downward_camera_is_under_the_uav():
    info = default_camera_info()
    pose = Pose(1.5, -2.0, 6.0, 0.0, 0.0, 0.7)
    x, y = pixel_to_floor(info.cx, info.cy, info, pose)
    assert (x, y) == pytest.approx((1.5, -2.0), abs=1e-9)


def test_image_top_is_body_forward():
    info = default_camera_info()
    pose = Pose(0.0, 0.0, 4.0, yaw=math.pi / 2)  # facing north
    x, y = pixel_to_floor(info.cx, 0.0, info, pose)
    assert y > 2.0 and abs(x) < 1e-6


def test_tilt_moves_the_centre_ray():
    info = default_camera_info()
    x, _ = pixel_to_floor(info.cx, info.cy, info, Pose(0.0, 0.0, 5.0, pitch=0.1))
    # positive pitch (about body y, left) lowers the nose, so the downward camera looks back
    assert x == pytest.approx(-5.0 * math.tan(0.1), rel=1e-6)


def test_offset_forward_camera_sees_floor_ahead_and_not_the_sky():
    info = front_camera_info()
    pose = Pose(1.0, 1.0, 0.0, yaw=0.0)
    pts = np.array([[4.0, 1.5, 0.0], [6.0, 0.2, 0.0]])
    uv, _ = project(pts, info, pose)
    for (u, v), p in zip(uv, pts, strict=True):
        assert pixel_to_floor(u, v, info, pose) == pytest.approx(tuple(p[:2]), abs=1e-6)
    with pytest.raises(ValueError, match="does not look at the floor"):
        pixel_to_floor(info.cx, 0.0, info, pose)


def test_homography_agrees_with_back_projection():
    info = default_camera_info()
    pose = POSES[1]
    h = plane_homography(info, pose, height=1.0)
    uv = np.array([[100.0, 50.0], [500.0, 400.0]])
    on_plane = pixels_to_plane(uv[:, 0], uv[:, 1], info, pose, height=1.0)
    back = np.column_stack([on_plane, np.ones(2)]) @ h.T
    np.testing.assert_allclose(back[:, :2] / back[:, 2:], uv, atol=1e-6)
