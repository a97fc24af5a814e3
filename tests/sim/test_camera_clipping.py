"""Box and wall faces are clipped, not clamped: near a wall at low altitude a face is drawn exactly
where an independent per-pixel ray cast (slab test against every box) says it is seen."""

import math

import cv2
import numpy as np
import pytest

from multibot.robots.camera import camera_pose, default_camera_info, project
from multibot.robots.interface import Pose
from multibot.sim import camera
from multibot.sim.camera import BOX_TOP, WALL_TOP, render_downward, wall_boxes
from multibot.sim.worldgen import generate_world

INFO = default_camera_info()
REPORTED = (309, Pose(-8.967, -9.5, 4.13, -0.179, -0.031, 0.177))  # the perception bug report


def _ray_cast(world, pose, info):
    """Per pixel: the face a ray from the lens meets before the floor (box index * 6 + slab face
    index), or -1 where it meets the floor; and the point it meets (h, w, 3) [m]."""
    r_wc, t_wc = camera_pose(info, pose)
    v, u = np.mgrid[0:info.height, 0:info.width].astype(float)
    rays = np.stack([(u - info.cx) / info.fx, (v - info.cy) / info.fy, np.ones_like(u)], -1)
    d = rays @ r_wc.T  # (h, w, 3) arena directions
    with np.errstate(divide="ignore", invalid="ignore"):
        t_floor = np.where(d[..., 2] < 0, -t_wc[2] / d[..., 2], np.inf)
        t_box = np.full(u.shape, np.inf)
        face = np.full(u.shape, -1)
        for n, box in enumerate(list(world.obstacles) + list(wall_boxes(world))):
            c, s = math.cos(box.yaw), math.sin(box.yaw)
            ox, oy = box.local(t_wc[0], t_wc[1])
            dx, dy = c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]
            lo, hi = np.full(u.shape, -np.inf), np.full(u.shape, np.inf)
            entered = np.zeros(u.shape, int)
            slabs = ((ox, dx, -box.w / 2, box.w / 2), (oy, dy, -box.h / 2, box.h / 2),
                     (t_wc[2], d[..., 2], 0.0, box.height))
            for axis, (o, dd, a, b) in enumerate(slabs):
                t1, t2 = (a - o) / dd, (b - o) / dd
                t1 = np.where(dd == 0, np.where((o >= a) & (o <= b), -np.inf, np.inf), t1)
                t2 = np.where(dd == 0, np.where((o >= a) & (o <= b), np.inf, -np.inf), t2)
                enter = np.minimum(t1, t2)
                entered = np.where(enter > lo, 2 * axis + (dd > 0), entered)
                lo, hi = np.maximum(lo, enter), np.minimum(hi, np.maximum(t1, t2))
            hit = (lo <= hi) & (lo > 0) & (lo < t_box)
            t_box = np.where(hit, lo, t_box)
            face = np.where(hit, 6 * n + entered, face)
    t_hit = np.minimum(t_box, t_floor)
    return np.where(t_box < t_floor, face, -1), t_wc + np.where(np.isfinite(t_hit), t_hit, 0.0
                                                                )[..., None] * d


def _box_colours():
    shades = camera._SHADE
    return {tuple(int(x) for x in s * np.array(col)) for col in (BOX_TOP, WALL_TOP)
            for s in shades}


def _floor_only(world, pose, monkeypatch):
    with monkeypatch.context() as m:
        m.setattr(camera, "_draw_boxes", lambda *args: None)
        return render_downward(world, pose, INFO)


def _near_wall_poses(n, seed):
    gen = np.random.default_rng(seed)
    out = [REPORTED]
    for _ in range(n):
        world_seed = int(gen.integers(0, 1000))
        half = generate_world(world_seed).half
        side = gen.integers(0, 4)
        along, off = gen.uniform(-half + 0.5, half - 0.5), half - gen.uniform(0.3, 1.5)
        x, y = [(along, off), (along, -off), (off, along), (-off, along)][side]
        out.append((world_seed, Pose(x, y, gen.uniform(1.0, 5.0), *gen.normal(0.0, 0.15, 2),
                                     gen.uniform(-math.pi, math.pi))))
    return out


@pytest.mark.parametrize(("world_seed", "pose"), _near_wall_poses(11, 7))
def test_faces_cover_exactly_the_pixels_where_boxes_are_seen(world_seed, pose, monkeypatch):
    world = generate_world(world_seed)
    img = render_downward(world, pose, INFO)
    floor = _floor_only(world, pose, monkeypatch)
    face, hit = _ray_cast(world, pose, INFO)
    face = face.astype(np.float32)
    kernel = np.ones((7, 7), np.uint8)  # 3 px away from every face edge (anti-aliasing) ...
    interior = cv2.erode(face, kernel) == cv2.dilate(face, kernel)
    interior[:3], interior[-3:], interior[:, :3], interior[:, -3:] = False, False, False, False
    # ... and away from the arena's corner columns, where two wall boxes overlap and the painter's
    # order (not clipping) decides the seams
    corner = (np.abs(hit[..., 0]) > world.half - 0.3) & (np.abs(hit[..., 1]) > world.half - 0.3)
    interior &= ~cv2.dilate(corner.astype(np.uint8), kernel).astype(bool)
    floor_px, solid_px = interior & (face < 0), interior & (face >= 0)
    # where the floor is seen, nothing is painted over it
    wrong = (img != floor).any(axis=2) & floor_px
    assert wrong.sum() == 0, f"{wrong.sum()} floor pixels covered by a face"
    # where a box or wall is seen, a face colour is drawn
    colours = np.array(sorted(_box_colours()))
    drawn = img[solid_px]
    bad = int((~(drawn[:, None, :] == colours[None]).all(axis=2).any(axis=1)).sum())
    assert bad == 0, f"{bad} of {len(drawn)} box pixels not drawn in a face colour"


def test_sticker_near_the_wall_in_the_bug_report_is_not_covered():
    seed, pose = REPORTED
    world = generate_world(seed)
    img = render_downward(world, pose, INFO)
    grey = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)
    seen = 0
    for mark in world.landmarks:
        uv, z = project(np.array([[mark.x, mark.y, 0.0]]), INFO, pose)
        u, v = np.round(uv[0]).astype(int)
        if z[0] > 0 and 10 <= u < INFO.width - 10 and 10 <= v < INFO.height - 10:
            seen += 1
            patch = grey[v - 10:v + 11, u - 10:u + 11]  # paper and ink, not wall grey
            assert ((patch > 230) | (patch < 60)).mean() > 0.8, \
                f"sticker {mark.number} at ({u}, {v}) covered"
    assert seen >= 1
