"""Training crops for the digit classifier, cut from simulator-rendered frames.

Three kinds of example per frame (``multibot.training.frames``):

1. every candidate the detector's own front end finds (``find_candidates``), labelled with the
   sticker it lies on and the crop rotation that makes it upright, or background;
2. hard positives: the projected outline of each wholly visible sticker with its corners jittered
   by a few per cent (segmentation error the front end may make on other frames);
3. hard negatives: quads at random places, quads shifted, shrunk or grown far off a sticker (a
   misaligned crop must not read as a digit), and the quads the front end finds on a sticker
   half hidden by a straight-edged occluder or by a box in the frame (a fragment of a 4 can
   look like a 7).

Labels come from the world description; the pixels only from the renderer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import cv2
import numpy as np

from multibot.robots.perception.candidates import (
    Candidate,
    find_candidates,
    order_clockwise,
    rectify,
)
from multibot.robots.perception.detector import class_index
from multibot.training.frames import Frame, Visible, crop_rotation, match, render_frames

JITTER = 0.05  # corner jitter of hard positives, fraction of the sticker's image size
OFFSET = (0.4, 0.8)  # centre shift of hard negatives, fraction of the sticker's image size
OCCLUDED = 1.0  # share of visible stickers also shown half hidden (as background)


@dataclass
class CropSet:
    crops: list[np.ndarray] = field(default_factory=list)
    labels: list[int] = field(default_factory=list)
    kinds: dict[str, int] = field(default_factory=dict)

    def add(self, crop: np.ndarray, label: int, kind: str) -> None:
        self.crops.append(crop)
        self.labels.append(label)
        self.kinds[kind] = self.kinds.get(kind, 0) + 1

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        if not self.crops:
            return np.zeros((0, 32, 32), np.uint8), np.zeros(0, np.int64)
        return np.stack(self.crops), np.asarray(self.labels, np.int64)


def _sticker_corners(frame: Frame, vis: Visible) -> np.ndarray:
    from multibot.domain.landmarks import STICKER_SIZE
    from multibot.robots.camera import default_camera_info, project

    m, h = vis.mark, STICKER_SIZE / 2
    c, s = math.cos(m.yaw), math.sin(m.yaw)
    local = np.array([[-h, -h], [h, -h], [h, h], [-h, h]])
    pts = np.column_stack([local[:, 0] * c - local[:, 1] * s + m.x,
                           local[:, 0] * s + local[:, 1] * c + m.y, np.zeros(4)])
    uv, _ = project(pts, default_camera_info(), frame.pose)
    return uv


def _random_quad(rng: np.random.Generator, centre: np.ndarray, size: float) -> np.ndarray:
    angle = rng.uniform(0, 2 * math.pi)
    k = np.arange(4) * math.pi / 2 + angle
    quad = centre + size / math.sqrt(2) * np.column_stack([np.cos(k), np.sin(k)])
    return quad + rng.normal(0, 0.04 * size, (4, 2))


def _whole(cand: Candidate, corners: np.ndarray, size_px: float) -> bool:
    """Whether every corner of ``cand`` lies near a corner of the sticker's outline."""
    d = np.linalg.norm(cand.corners[:, None, :] - corners[None, :, :], axis=2)
    return bool((d.min(axis=1) < 0.2 * size_px).all())


def _occluded(gray: np.ndarray, corners: np.ndarray, vis: Visible, rng: np.random.Generator,
              out: CropSet) -> None:
    """Hard negatives: a straight-edged occluder (a box's image) over 35-65 % of the sticker; the
    front end's quads of what stays visible must not read as any digit."""
    h, w = gray.shape
    r = int(1.6 * vis.size_px)
    x0, y0 = max(int(vis.u) - r, 0), max(int(vis.v) - r, 0)
    x1, y1 = min(int(vis.u) + r, w), min(int(vis.v) + r, h)
    roi = gray[y0:y1, x0:x1].copy()
    phi = rng.uniform(0, 2 * math.pi)
    normal = np.array([math.cos(phi), math.sin(phi)])
    proj = (corners - (x0, y0)) @ normal
    cut = proj.min() + rng.uniform(0.35, 0.65) * (proj.max() - proj.min())
    yy, xx = np.mgrid[0:y1 - y0, 0:x1 - x0]
    mask = xx * normal[0] + yy * normal[1] < cut
    shade = float(rng.uniform(50, 165))
    roi[mask] = np.clip(shade + rng.normal(0, 2, int(mask.sum())), 0, 255).astype(np.uint8)
    for cand in find_candidates(roi):
        cu, cv_ = cand.centre
        if math.hypot(cu + x0 - vis.u, cv_ + y0 - vis.v) < 0.8 * vis.size_px:
            out.add(rectify(roi, cand), 0, "occluded")


def frame_crops(frame: Frame, rng: np.random.Generator, out: CropSet) -> None:
    """Add the labelled crops of one frame to ``out``."""
    gray = cv2.cvtColor(frame.image, cv2.COLOR_BGR2GRAY)
    for cand in find_candidates(gray):
        vis = match(*cand.centre, cand.size_px, frame.visible)
        if vis is None:
            out.add(rectify(gray, cand), 0, "candidate_background")
        elif vis.full:
            out.add(rectify(gray, cand), class_index(vis.mark.number, crop_rotation(cand, vis)),
                    "candidate_digit")
        elif not _whole(cand, _sticker_corners(frame, vis), vis.size_px):
            out.add(rectify(gray, cand), 0, "partial_background")  # a fragment of a hidden one
    h, w = gray.shape
    for vis in frame.visible:
        if not vis.full:
            continue
        corners = _sticker_corners(frame, vis)
        for _ in range(2):
            quad = corners + rng.normal(0, JITTER * vis.size_px, (4, 2))
            cand = Candidate(order_clockwise(quad))
            out.add(rectify(gray, cand), class_index(vis.mark.number, crop_rotation(cand, vis)),
                    "jittered_digit")
        if rng.random() < OCCLUDED:
            _occluded(gray, corners, vis, rng, out)
        kind = rng.integers(3)
        centre = np.array([vis.u, vis.v])
        if kind == 0:  # shifted
            ang = rng.uniform(0, 2 * math.pi)
            centre = centre + rng.uniform(*OFFSET) * vis.size_px * np.array([math.cos(ang),
                                                                               math.sin(ang)])
            size = vis.size_px * rng.uniform(0.8, 1.2)
        elif kind == 1:  # part of the sticker
            size = vis.size_px * rng.uniform(0.3, 0.55)
            centre = centre + rng.uniform(-0.25, 0.25, 2) * vis.size_px
        else:  # sticker and surroundings
            size = vis.size_px * rng.uniform(1.7, 2.5)
        out.add(rectify(gray, Candidate(order_clockwise(_random_quad(rng, centre, size)))), 0,
                "misaligned")
    for _ in range(2):
        size = float(rng.uniform(10, 90))
        centre = rng.uniform([size, size], [w - size, h - size])
        if match(float(centre[0]), float(centre[1]), size, frame.visible) is None and not any(
                math.hypot(centre[0] - v.u, centre[1] - v.v) < 0.6 * (v.size_px + size)
                for v in frame.visible):
            out.add(rectify(gray, Candidate(order_clockwise(_random_quad(rng, centre, size)))), 0,
                    "random_background")


# wider than the benchmark's conditions: higher, more tilted, noisier and blurrier frames
TRAIN_RENDER: dict[str, Any] = {"altitude": (1.5, 12.0), "tilt": 0.08,
                                "noise": (0.0, 2.0, 4.0, 6.0, 8.0), "blur": (0.0, 1.5)}


def build(seeds: range | list[int], frames_per_world: int, seed: int = 0,
          render: dict[str, Any] | None = None) -> CropSet:
    """Crops from ``frames_per_world`` random frames over each world of ``seeds``, rendered with
    ``render`` options (``render_frames``; default ``TRAIN_RENDER``)."""
    rng = np.random.default_rng(seed)
    out = CropSet()
    options = TRAIN_RENDER if render is None else render
    for frame in render_frames(seeds, frames_per_world, rng, **options):
        frame_crops(frame, rng, out)
    return out
