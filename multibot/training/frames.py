"""Labelled camera frames from the simulator: random UAV poses over random worlds.

Used both to train the digit classifier (crops of the candidates found in each frame, labelled
by matching them to where the stickers project) and to benchmark the detector on worlds never
used in training. Images come from the simulator's camera renderer
(``multibot.sim.camera.render_downward``); the ground truth is used only for labels and scoring.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import cv2
import numpy as np

from multibot.domain.landmarks import STICKER_SIZE
from multibot.robots.camera import default_camera_info, project
from multibot.robots.interface import CameraInfo, Pose
from multibot.robots.perception.candidates import EDGE, Candidate, crop_homography
from multibot.sim.world import Landmark, WorldSpec

ALTITUDE = (1.5, 11.0)  # [m] range of UAV altitudes sampled
TILT_STD = 0.06  # [rad] std of roll and pitch (clipped at 3 std)


@dataclass(frozen=True)
class Visible:
    """A sticker in a frame: projected centre (u, v) [px], expected size [px], direction of its
    "up" in the image (du, dv), and whether it is wholly in view and unoccluded (scored)."""

    mark: Landmark
    u: float
    v: float
    size_px: float
    up: tuple[float, float]
    full: bool


@dataclass(frozen=True)
class Frame:
    world: WorldSpec
    pose: Pose
    image: np.ndarray
    visible: tuple[Visible, ...]


def sample_pose(world: WorldSpec, rng: np.random.Generator, near: float = 0.75,
                altitude: tuple[float, float] = ALTITUDE, tilt: float = TILT_STD) -> Pose:
    """A UAV pose: altitude [m] uniform in ``altitude``, roll and pitch of std ``tilt`` [rad], any
    yaw; over a sticker with probability ``near`` (anywhere in its footprint), else anywhere."""
    z = float(rng.uniform(*altitude))
    roll, pitch = np.clip(rng.normal(0.0, tilt, 2), -3 * tilt, 3 * tilt)
    yaw = float(rng.uniform(-math.pi, math.pi))
    if world.landmarks and rng.random() < near:
        mark = world.landmarks[int(rng.integers(len(world.landmarks)))]
        reach = 0.9 * z
        x, y = mark.x + rng.uniform(-reach, reach), mark.y + rng.uniform(-reach, reach)
    else:
        x, y = rng.uniform(-world.half, world.half, 2)
    lim = world.half - 0.5
    return Pose(float(np.clip(x, -lim, lim)), float(np.clip(y, -lim, lim)), z, float(roll),
                float(pitch), yaw)


def _box_hulls(world: WorldSpec, info: CameraInfo, pose: Pose) -> list[np.ndarray]:
    """Image outlines of the obstacles (convex hulls of their projected vertices)."""
    hulls = []
    for box in world.obstacles:
        base = box.corners()
        verts = np.vstack([np.column_stack([base, np.zeros(4)]),
                           np.column_stack([base, np.full(4, box.height)])])
        uv, depth = project(verts, info, pose)
        if (depth <= 0.05).any():
            continue
        hulls.append(cv2.convexHull(uv.astype(np.float32)))
    return hulls


def visible_stickers(world: WorldSpec, info: CameraInfo, pose: Pose) -> tuple[Visible, ...]:
    """The stickers whose centre projects into the image, with their image geometry."""
    out = []
    hulls = _box_hulls(world, info, pose)
    h = STICKER_SIZE / 2
    for mark in world.landmarks:
        c, s = math.cos(mark.yaw), math.sin(mark.yaw)
        local = np.array([[0, 0], [-h, -h], [h, -h], [h, h], [-h, h], [-s * 0.3, c * 0.3]])
        pts = np.column_stack([local[:, 0] * c - local[:, 1] * s + mark.x,
                               local[:, 0] * s + local[:, 1] * c + mark.y, np.zeros(len(local))])
        pts[5, :2] = (mark.x - s * 0.3, mark.y + c * 0.3)
        uv, depth = project(pts, info, pose)
        if (depth <= 0.05).any():
            continue
        u, v = uv[0]
        if not (0 <= u < info.width and 0 <= v < info.height):
            continue
        corners = uv[1:5]
        inside = ((corners[:, 0] > EDGE + 1) & (corners[:, 0] < info.width - EDGE - 2)
                  & (corners[:, 1] > EDGE + 1) & (corners[:, 1] < info.height - EDGE - 2)).all()
        hidden = any(cv2.pointPolygonTest(hull, (float(p[0]), float(p[1])), False) >= 0
                     for hull in hulls for p in uv[:5])
        size = float(np.sqrt(abs(cv2.contourArea(corners.astype(np.float32)))))
        out.append(Visible(mark, float(u), float(v), size,
                           (float(uv[5, 0] - u), float(uv[5, 1] - v)), bool(inside and not hidden)))
    return tuple(out)


def match(u: float, v: float, size_px: float, visible: tuple[Visible, ...]) -> Visible | None:
    """The sticker whose centre lies within half a sticker of (u, v) and whose image size is
    close to ``size_px``; None if none."""
    best, best_d = None, math.inf
    for vis in visible:
        d = math.hypot(u - vis.u, v - vis.v)
        if d < 0.3 * vis.size_px and 0.6 < size_px / max(vis.size_px, 1e-6) < 1.6 and d < best_d:
            best, best_d = vis, d
    return best


def crop_rotation(candidate: Candidate, vis: Visible) -> int:
    """How many 90 deg counter-clockwise turns make the sticker upright in the candidate's crop."""
    pts = np.array([[[vis.u, vis.v], [vis.u + vis.up[0], vis.v + vis.up[1]]]], np.float64)
    (a, b) = cv2.perspectiveTransform(pts, crop_homography(candidate).astype(np.float64))[0]
    theta = math.atan2(b[0] - a[0], -(b[1] - a[1]))  # clockwise from the crop's up
    return int(round(theta / (math.pi / 2))) % 4


def render_frames(seeds: range | list[int], frames_per_world: int, rng: np.random.Generator,
                  info: CameraInfo | None = None, *,
                  noise: tuple[float, ...] = (0.0, 2.0, 4.0, 6.0),
                  blur: tuple[float, float] = (0.0, 1.0), altitude: tuple[float, float] = ALTITUDE,
                  tilt: float = TILT_STD, colour: bool = True) -> Iterator[Frame]:
    """Frames from the simulator's downward camera over the worlds of ``seeds``, with pixel noise
    std [grey levels] drawn from ``noise``, blur sigma [px] uniform in ``blur`` (none below
    0.3 px), poses as ``sample_pose``; BGR, or with ``colour=False`` the grey frames the
    simulator gives the robot layer."""
    from multibot.sim.camera import render_downward
    from multibot.sim.worldgen import generate_world

    info = info or default_camera_info()
    for seed in seeds:
        world = generate_world(int(seed))
        for _ in range(frames_per_world):
            pose = sample_pose(world, rng, altitude=altitude, tilt=tilt)
            sigma = float(noise[int(rng.integers(len(noise)))])
            b = float(rng.uniform(*blur))
            image = render_downward(world, pose, info, noise=sigma, blur=b if b > 0.3 else 0.0,
                                    rng=rng, colour=colour)
            yield Frame(world, pose, image, visible_stickers(world, info, pose))
