"""The floor texture of a world: concrete, a 1 m grid and the digit stickers, as a mipmap pyramid.

Built once per world (cached; ``WorldSpec`` is frozen and hashable) at ``BASE_RES`` = 1 cm per
pixel, so a 0.8 m sticker is 80 texture pixels; coarser levels (2, 4, 8 cm) come from
``cv2.pyrDown``. Stickers are pasted 4x supersampled and area-averaged down (anti-aliased
edges). The camera picks the coarsest level still finer than its ground sample distance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import cv2
import numpy as np

from multibot.domain.landmarks import STICKER_SIZE
from multibot.sim.stickers import sticker_texture
from multibot.sim.world import WorldSpec

BASE_RES = 0.01  # [m/px] finest texture level
LEVELS = 4
BORDER = 0.3  # [m] texture beyond the walls (then the constant ``OUTSIDE`` colour)
FLOOR = (168, 176, 180)  # BGR light concrete
GRID_LINE = (140, 148, 152)
OUTSIDE = (80, 90, 95)
SUPERSAMPLE = 4


@dataclass(frozen=True)
class FloorLevel:
    image: np.ndarray  # BGR uint8
    res: float  # [m/px]
    tex_from_world: np.ndarray  # 3x3: arena (x, y, 1) -> texture pixel (col, row, 1)
    outside: tuple[int, int, int]


def _tex_from_world(half: float, res: float, off: float = 0.5) -> np.ndarray:
    """Pixel centres at integer coordinates: col = (x + half)/res - off, row = (half - y)/res - off
    (``off`` = 0.5 at the base level; pyrDown keeps pixel 2i's centre, so level L has
    ``off = 0.5 / 2**L``)."""
    return np.array([[1 / res, 0, half / res - off], [0, -1 / res, half / res - off], [0, 0, 1]])


def _paste_sticker(img: np.ndarray, number: int, x: float, y: float, yaw: float,
                   half: float, res: float) -> None:
    """Paste sticker ``number`` centred at (x, y), its "up" along ``yaw`` + 90 deg."""
    ss = SUPERSAMPLE
    n = int(round(STICKER_SIZE / res)) * ss  # texture px at the supersampled scale
    tex = sticker_texture(number, n)
    c, s = math.cos(yaw), math.sin(yaw)
    # sticker texture pixel (col, row) -> sticker frame (sx, sy) [m]
    k = STICKER_SIZE / n
    t_local = np.array([[k, 0, k / 2 - STICKER_SIZE / 2], [0, -k, STICKER_SIZE / 2 - k / 2],
                        [0, 0, 1]])
    t_world = np.array([[c, -s, x], [s, c, y], [0, 0, 1]]) @ t_local
    t_tex = _tex_from_world(half, res) @ t_world  # -> floor px at base scale
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * STICKER_SIZE / 2
    world_c = corners @ np.array([[c, s], [-s, c]]) + (x, y)
    px = np.column_stack([(world_c[:, 0] + half) / res - 0.5, (half - world_c[:, 1]) / res - 0.5])
    x0, y0 = np.floor(px.min(0)).astype(int) - 2
    x1, y1 = np.ceil(px.max(0)).astype(int) + 3
    x0, y0 = max(x0, 0), max(y0, 0)
    x1, y1 = min(x1, img.shape[1]), min(y1, img.shape[0])
    if x1 <= x0 or y1 <= y0:
        return
    # ROI at ss x: roi pixel (i, j) centre  <->  base px ((j + 0.5)/ss - 0.5 + x0, ...)
    shift = np.array([[ss, 0, ss * (0.5 - x0) - 0.5], [0, ss, ss * (0.5 - y0) - 0.5], [0, 0, 1]])
    m = (shift @ t_tex)[:2]
    size = ((x1 - x0) * ss, (y1 - y0) * ss)
    warped = cv2.warpAffine(tex, m, size, flags=cv2.INTER_LINEAR, borderValue=(0, 0, 0))
    mask = cv2.warpAffine(np.full(tex.shape[:2], 255, np.uint8), m, size, flags=cv2.INTER_LINEAR)
    small = cv2.resize(warped, (x1 - x0, y1 - y0), interpolation=cv2.INTER_AREA).astype(np.float32)
    alpha = cv2.resize(mask, (x1 - x0, y1 - y0), interpolation=cv2.INTER_AREA)
    alpha = (alpha.astype(np.float32) / 255.0)[:, :, None]
    roi = img[y0:y1, x0:x1].astype(np.float32)
    img[y0:y1, x0:x1] = np.clip(roi * (1 - alpha) + small * alpha + 0.5, 0, 255).astype(np.uint8)


def _texture_half(world: WorldSpec) -> float:
    """Half side [m] of the texture: arena plus border, rounded to a multiple of 8 pixels."""
    n = int(math.ceil(2 * (world.half + BORDER) / BASE_RES / 8)) * 8
    return n * BASE_RES / 2


def _base_texture(world: WorldSpec, res: float) -> np.ndarray:
    half = _texture_half(world)
    n = int(round(2 * half / res))
    img = np.empty((n, n, 3), np.uint8)
    img[:] = FLOOR
    # faint concrete mottling, fixed pattern (not part of any run's randomness)
    gen = np.random.default_rng(7)
    coarse = gen.normal(0.0, 6.0, (n // 32 + 2, n // 32 + 2)).astype(np.float32)
    mottle = cv2.resize(coarse, (n, n), interpolation=cv2.INTER_CUBIC)
    img[:] = np.clip(img.astype(np.float32) + mottle[:, :, None], 0, 255).astype(np.uint8)
    # 1 m grid lines (2 cm wide)
    width = max(1, int(round(0.02 / res)))
    for k in range(-int(world.half), int(world.half) + 1):
        p = int(round((k + half) / res))
        img[:, max(p - width // 2, 0):p + (width + 1) // 2] = GRID_LINE
        img[max(p - width // 2, 0):p + (width + 1) // 2, :] = GRID_LINE
    # outside the walls
    inner0 = int(round((half - world.half) / res))
    inner1 = n - inner0
    img[:inner0], img[inner1:], img[:, :inner0], img[:, inner1:] = (OUTSIDE,) * 4
    for mark in world.landmarks:
        _paste_sticker(img, mark.number, mark.x, mark.y, mark.yaw, half, res)
    return img


@lru_cache(maxsize=8)
def floor_pyramid(world: WorldSpec) -> tuple[FloorLevel, ...]:
    """The floor texture of ``world`` at 1, 2, 4, 8 cm per pixel (read-only arrays)."""
    half = _texture_half(world)
    img = _base_texture(world, BASE_RES)
    levels = []
    for i in range(LEVELS):
        if i:
            img = cv2.pyrDown(img)
        img.setflags(write=False)
        res = BASE_RES * 2**i
        levels.append(FloorLevel(img, res, _tex_from_world(half, res, 0.5 / 2**i), OUTSIDE))
    return tuple(levels)


def floor_level(pyramid: tuple[FloorLevel, ...], gsd: float) -> FloorLevel:
    """The coarsest level whose resolution is still at or below the ground sample distance
    ``gsd`` [m/px] (with 25 % slack)."""
    chosen = pyramid[0]
    for level in pyramid:
        if level.res <= gsd * 1.25:
            chosen = level
    return chosen
