"""Camera geometry: what a camera at a known pose must see, derived by hand, not by the renderer."""

import math

import cv2
import numpy as np
import pytest

from multibot.domain.landmarks import STICKER_SIZE
from multibot.robots.camera import default_camera_info, front_camera_info, project
from multibot.robots.interface import Pose
from multibot.sim.camera import render, render_downward, render_grey
from multibot.sim.stickers import sticker_texture
from multibot.sim.world import Box, Landmark, WorldSpec

INFO = default_camera_info()


def _expected_sticker(number, mark, pose):
    """Hand-derived image of a sticker's digit and bar (its border left out) seen by a level
    downward camera over a bare floor: pixel (u, v) sees the body point bx = -(v - cy) h / f,
    by = -(u - cx) h / f (image up = body forward, image right = body right)."""
    h, f = pose.z, INFO.fx
    v, u = np.mgrid[0:INFO.height, 0:INFO.width].astype(float)
    bx, by = -(v - INFO.cy) * h / f, -(u - INFO.cx) * h / f
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    wx, wy = pose.x + c * bx - s * by, pose.y + s * bx + c * by
    dx, dy = wx - mark.x, wy - mark.y
    cm, sm = math.cos(mark.yaw), math.sin(mark.yaw)
    sx, sy = cm * dx + sm * dy, -sm * dx + cm * dy  # sticker frame, "up" = +sy
    n = 256
    col = ((sx / STICKER_SIZE + 0.5) * n).astype(int)
    row = ((0.5 - sy / STICKER_SIZE) * n).astype(int)
    inside = (col >= 0.15 * n) & (col < 0.85 * n) & (row >= 0.15 * n) & (row < 0.9 * n)
    grey = cv2.cvtColor(sticker_texture(number, n), cv2.COLOR_BGR2GRAY).astype(float)
    out = np.full(u.shape, np.nan)
    out[inside] = grey[row[inside], col[inside]]
    return out


def _corr(a, b):
    ok = ~np.isnan(b)
    a, b = a[ok] - a[ok].mean(), b[ok] - b[ok].mean()
    return float((a * b).sum() / math.sqrt((a * a).sum() * (b * b).sum()))


@pytest.mark.parametrize("altitude", [3.0, 5.0, 8.0])
@pytest.mark.parametrize("uav_yaw", [0.0, 1.1, -2.5])
def test_camera_above_sticker_6_sees_a_6_at_the_centre_at_its_size(altitude, uav_yaw):
    mark = Landmark(6, 1.5, -2.0, 0.7)
    world = WorldSpec(20.0, (), (mark,))
    pose = Pose(mark.x, mark.y, altitude, yaw=uav_yaw)
    img = render_downward(world, pose, INFO)
    grey = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY).astype(float)
    white = grey > 230
    ys, xs = np.nonzero(white)
    # centred: the white of the sticker is symmetric about the principal point
    assert abs(xs.mean() - INFO.cx) < 2.0 and abs(ys.mean() - INFO.cy) < 2.0
    # size: the sticker's side spans f * S / h pixels (area of a square, white + black ink)
    side = INFO.fx * STICKER_SIZE / altitude
    near = np.zeros_like(white)
    r = int(0.9 * side)
    near[int(INFO.cy) - r:int(INFO.cy) + r + 2, int(INFO.cx) - r:int(INFO.cx) + r + 2] = True
    ys, xs = np.nonzero(near & ((grey > 205) | (grey < 120)))  # paper and ink, not the floor
    hull = cv2.convexHull(np.column_stack([xs, ys]).astype(np.float32))
    assert cv2.contourArea(hull) == pytest.approx(side * side, rel=0.08)
    # it reads as a 6, not a 9 (same sticker turned by 180 deg) and not as another digit
    six = _corr(grey, _expected_sticker(6, mark, pose))
    assert six > 0.8
    for other in (9, 8, 5, 3):
        assert six > _corr(grey, _expected_sticker(other, mark, pose)) + 0.1


def test_box_top_appears_at_the_size_its_height_implies():
    box = Box(0.0, 0.0, 2.0, 2.0, 0.0, 1.5)
    world = WorldSpec(20.0, (box,), ())
    altitude = 6.0
    img = render_downward(world, Pose(0.0, 0.0, altitude, yaw=0.0), INFO)
    row = img[int(INFO.cy)].astype(int)
    top = np.abs(row - np.array([70, 120, 185])).sum(1) < 30
    expected = INFO.fx * box.w / (altitude - box.height)  # the top, nearer than the floor
    assert top.sum() == pytest.approx(expected, abs=3)


def test_projection_matches_the_rendered_floor():
    mark = Landmark(3, 2.0, 1.0, 0.0)
    world = WorldSpec(20.0, (), (mark,))
    pose = Pose(0.5, 0.0, 5.0, roll=0.1, pitch=-0.15, yaw=0.4)  # tilted
    img = render_downward(world, pose, INFO)
    (u, v), = project(np.array([[mark.x, mark.y, 0.0]]), INFO, pose)[0]
    grey = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)
    ys, xs = np.nonzero(grey > 230)
    assert abs(xs.mean() - u) < 3 and abs(ys.mean() - v) < 3


def test_render_is_pure_and_deterministic():
    world = WorldSpec(20.0, (Box(1, 1, 1, 1, 0.3, 1.0),), (Landmark(2, -1, -1, 0.2),))
    pose = Pose(0, 0, 4, 0.05, 0.02, 0.3)
    a = render_downward(world, pose, INFO, noise=3.0, rng=np.random.default_rng(5))
    b = render_downward(world, pose, INFO, noise=3.0, rng=np.random.default_rng(5))
    assert a.dtype == np.uint8 and a.shape == (480, 640, 3)
    assert a.tobytes() == b.tobytes()
    assert a.tobytes() != render_downward(world, pose, INFO).tobytes()


def test_front_camera_sees_sky_above_and_a_box_ahead():
    info = front_camera_info()
    world = WorldSpec(20.0, (Box(4.0, 0.0, 1.0, 2.0, 0.0, 1.0),), ())
    img = render(world, Pose(0.0, 0.0, 0.0, yaw=0.0), info)
    assert np.abs(img[2, info.width // 2].astype(int) - (235, 206, 170)).sum() < 20  # sky
    centre = img[int(info.cy), int(info.cx)].astype(int)
    assert centre[2] > centre[0] + 40  # the box's brown face straight ahead
    side = render(world, Pose(0.0, 0.0, 0.0, yaw=math.pi / 2), info)
    assert not (side[int(info.cy), int(info.cx)].astype(int)[2] > 150)  # not when facing away


@pytest.mark.parametrize(("roll", "pitch"), [(0.0, 0.1), (0.12, 0.0), (-0.08, -0.05)])
def test_tilt_moves_the_nadir_as_a_pinhole_predicts(roll, pitch):
    """Nose down (pitch > 0) tips the belly camera backward, so the point below slides toward
    the image top (= body forward); right side down (roll > 0) tips it left, so the point
    slides to the right."""
    mark = Landmark(4, 0.0, 0.0, 0.0)
    world = WorldSpec(20.0, (), (mark,))
    pose = Pose(0.0, 0.0, 6.0, roll=roll, pitch=pitch, yaw=0.9)
    grey = cv2.cvtColor(render_downward(world, pose, INFO), cv2.COLOR_BGR2GRAY)
    ys, xs = np.nonzero(grey > 230)
    # R = Rz Ry Rx; the nadir ray in the body frame is R^T (0, 0, -1); in the camera (x = -y_b,
    # y = -x_b, z = -z_b): ray_c = (sin(roll) cos(pitch), -sin(pitch), cos(roll) cos(pitch))
    u = INFO.cx + INFO.fx * math.sin(roll) * math.cos(pitch) / (math.cos(roll) * math.cos(pitch))
    v = INFO.cy + INFO.fy * -math.sin(pitch) / (math.cos(roll) * math.cos(pitch))
    assert abs(xs.mean() - u) < 2.0 and abs(ys.mean() - v) < 2.0


def test_noise_has_the_asked_statistics_saturates_and_varies_per_draw():
    from multibot.sim.camera import add_noise

    grey = np.full((480, 640, 3), 128, np.uint8)
    rng = np.random.default_rng(3)
    a, b = add_noise(grey, 2.0, rng), add_noise(grey, 2.0, rng)
    d = a.astype(float) - 128
    assert abs(d.mean()) < 0.05 and abs(d.std() - 2.0) < 0.05
    # neighbouring pixels and channels are independent, and each draw is a new pattern
    assert abs(np.corrcoef(d[:, :-1].ravel(), d[:, 1:].ravel())[0, 1]) < 0.02
    assert abs(np.corrcoef(d[..., 0].ravel(), d[..., 1].ravel())[0, 1]) < 0.02
    assert not np.array_equal(a, b)
    white = add_noise(np.full((4, 4, 3), 255, np.uint8), 2.0, rng)
    assert white.min() >= 240 and white.max() == 255  # saturates, never wraps


def test_timing_the_stages_leaves_the_frame_as_it_is():
    world = WorldSpec(20.0, (Box(1, 1, 1, 1, 0.3, 1.0),), (Landmark(2, -1, -1, 0.2),))
    pose = Pose(0, 0, 4, 0.05, 0.02, 0.3)
    totals: dict[str, float] = {}
    timed = render_grey(world, pose, INFO, noise=2.0, rng=np.random.default_rng(1), stages=totals)
    plain = render_grey(world, pose, INFO, noise=2.0, rng=np.random.default_rng(1))
    assert timed.grey.tobytes() == plain.grey.tobytes()
    assert {"set_up", "tile_warp", "tile_pyrup", "stickers", "outside_sky", "boxes",
            "blur_noise"} == totals.keys()
    assert all(v >= 0 for v in totals.values())
