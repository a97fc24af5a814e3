"""The floor of a world as cameras see it: concrete, a 1 m grid and the digit stickers.

Neither memory nor rendering cost grows with the arena:

* the concrete (a faint fixed mottle) and the 1 m grid lines are one periodic tile, ``TILE`` m
  square, repeated wherever the floor is seen; grey, as a mipmap pyramid at 1, 2, 4, 8 cm per
  pixel (``cv2.pyrDown`` on the wrapped tile, so every level stays periodic);
* each sticker is a small patch in its own frame at each level (the sticker, 4x supersampled
  and area-averaged, inside a ring of ``RING`` texels of the floor it lies on), warped over the
  floor with ``BORDER_TRANSPARENT``: only the texels of the patch are written,
  and the ring blends the sticker's edge into the floor as a single texture would.

``draw_floor`` renders the floor for any homography (arena plane -> image) in grey: one warp of
the tile level nearest (in log scale, as OpenGL's nearest-mipmap rule) to the ground sample
distance of a half-resolution image, doubled by ``cv2.pyrUp`` (measured cheaper than one warp
at full resolution: 0.18 against 0.43 ms on a flight at 5 m), then the patches that fall in
the image, at full resolution from the finer level (the stickers are what the detector reads).
The
parts of the plane beyond the walls are the callers' (a constant ``OUTSIDE`` colour). OpenCV
samples through 16-bit fixed-point maps, so the tile is shifted by whole periods to lie under
the view before each warp (texel coordinates stay small whatever the arena); two by two periods
are stored, so a downward view always lies inside them (no border handling: OpenCV's wrapped
border would cost half again), and what lies beyond them -- only near a front camera's horizon,
10 m away and more -- is the floor's mean grey, as a coarse enough mip level would give.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache, wraps
from typing import TypeVar

import cv2
import numpy as np

from multibot.domain.landmarks import STICKER_SIZE
from multibot.sim.stickers import sticker_texture
from multibot.sim.world import WorldSpec

BASE_RES = 0.01  # [m/px] finest texture level
LEVELS = 4
TILE = 20.0  # [m] period of the concrete and grid pattern (whole metres, a multiple of 8 texels)
FLOOR_GREY = 176  # light concrete
GRID_GREY = 148
OUTSIDE = (80, 90, 95)  # BGR, beyond the walls
SUPERSAMPLE = 4
RING = 3  # [texels] floor around a sticker in its patch
TILE_SLACK = math.sqrt(2)  # the tile's level: the nearest in log scale (OpenGL's nearest mipmap)


T = TypeVar("T")


def per_world(fn: Callable[[WorldSpec], T]) -> Callable[[WorldSpec], T]:
    """``lru_cache(maxsize=8)`` of a function of one world, tried by identity first: hashing a
    ``WorldSpec`` walks every box and sticker, and cameras ask every frame."""
    cached = lru_cache(maxsize=8)(fn)
    last: list[tuple[WorldSpec, T]] = []

    @wraps(fn)
    def lookup(world: WorldSpec) -> T:
        if last and last[0][0] is world:
            return last[0][1]
        value = cached(world)
        last[:] = [(world, value)]  # one item replaced at once: safe across threads
        return value

    return lookup


class StageClock:
    """Adds the CPU time since the previous mark to named stages of a render (``totals``, s),
    for ``multibot bench sim``; a render given none does no timing."""

    def __init__(self, totals: dict[str, float]) -> None:
        self.totals = totals
        self.last = time.process_time()

    def mark(self, stage: str) -> None:
        now = time.process_time()
        self.totals[stage] = self.totals.get(stage, 0.0) + now - self.last
        self.last = now


@dataclass(frozen=True)
class Patch:
    """One sticker's texture at one level: ``image`` grey, ``world_from_tex`` 3x3 maps a texel
    (col, row, 1) to the arena plane (x, y, 1)."""

    image: np.ndarray
    world_from_tex: np.ndarray


@dataclass(frozen=True)
class FloorLevel:
    """The periodic tile at one level: texel (col, row) centre at arena
    (x, y) = (-TILE/2 + (col + off) res, TILE/2 - (row + off) res), ``off`` = 0.5 / 2**level."""

    image: np.ndarray  # grey uint8, 2 x 2 periods (2 TILE / res texels square)
    res: float  # [m/px]
    off: float
    patches: tuple[Patch, ...]
    corners: np.ndarray  # (patches, 4, 3) each patch's outline on the arena plane (x, y, 1)
    mean: int  # the floor's mean grey: what lies beyond the stored periods (near a horizon)

    @property
    def period(self) -> int:
        """Texels in one period of the pattern."""
        return self.image.shape[0] // 2


def _mottled_tile(n: int) -> np.ndarray:
    """Light concrete with a faint periodic mottle (fixed pattern, 40 cm features) and the 1 m
    grid lines (2 cm wide, centred on whole metres), ``n`` x ``n`` texels at ``BASE_RES``."""
    coarse_n = int(round(TILE / 0.4))
    scale = n // coarse_n
    gen = np.random.default_rng(7)  # a fixed pattern, not part of any run's randomness
    coarse = gen.normal(0.0, 5.0, (coarse_n, coarse_n)).astype(np.float32)
    padded = np.pad(coarse, 2, mode="wrap")
    up = cv2.resize(padded, (padded.shape[1] * scale, padded.shape[0] * scale),
                    interpolation=cv2.INTER_CUBIC)
    mottle = up[2 * scale:2 * scale + n, 2 * scale:2 * scale + n]
    img = np.clip(FLOOR_GREY + mottle + 0.5, 0, 255).astype(np.uint8)
    per_m = int(round(1.0 / BASE_RES))
    width = max(1, int(round(0.02 / BASE_RES)))
    lines = np.concatenate([(np.arange(0, n, per_m) + d) % n
                            for d in range(-(width // 2), (width + 1) // 2)])
    img[:, lines] = GRID_GREY
    img[lines, :] = GRID_GREY
    return img


def _down(img: np.ndarray) -> np.ndarray:
    """``cv2.pyrDown`` of a periodic image, kept periodic (wrapped border)."""
    pad = 4
    return cv2.pyrDown(cv2.copyMakeBorder(img, pad, pad, pad, pad, cv2.BORDER_WRAP))[
        pad // 2:-pad // 2, pad // 2:-pad // 2]


def tile_from_world(res: float, off: float) -> np.ndarray:
    """3x3: arena (x, y, 1) -> tile texel (col, row, 1), before any shift by whole periods."""
    h = TILE / 2
    return np.array([[1 / res, 0, h / res - off], [0, -1 / res, h / res - off], [0, 0, 1]])


def _patch(tile: np.ndarray, res: float, off: float, number: int, x: float, y: float,
           yaw: float) -> Patch:
    """Sticker ``number`` at (x, y), its "up" along ``yaw`` + 90 deg, on the floor texels of
    ``tile`` (one level) around it."""
    side = int(round(STICKER_SIZE / res))
    n = side + 2 * RING
    c, s = math.cos(yaw), math.sin(yaw)
    # patch texel (i, j) centre -> sticker frame (sx, sy) -> arena (x, y)
    local = np.array([[res, 0, (0.5 - n / 2) * res], [0, -res, (n / 2 - 0.5) * res], [0, 0, 1]])
    world_from_tex = np.array([[c, -s, x], [s, c, y], [0, 0, 1]]) @ local
    # the floor under the patch: tile texels resampled (wrapped) into the patch frame
    t = tile_from_world(res, off) @ world_from_tex
    shift = np.floor(t[:2, 2] / tile.shape[0]) * tile.shape[0]
    t[:2, 2] -= shift
    img = cv2.warpAffine(tile, t[:2], (n, n), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                         borderMode=cv2.BORDER_WRAP)
    ink = cv2.cvtColor(sticker_texture(number, side * SUPERSAMPLE), cv2.COLOR_BGR2GRAY)
    img[RING:RING + side, RING:RING + side] = cv2.resize(ink, (side, side),
                                                         interpolation=cv2.INTER_AREA)
    img.setflags(write=False)
    return Patch(img, world_from_tex)


def _outline(patch: Patch) -> np.ndarray:
    k = patch.image.shape[0] - 0.5
    tex = np.array([[-0.5, -0.5, 1], [k, -0.5, 1], [k, k, 1], [-0.5, k, 1]])
    return tex @ patch.world_from_tex.T


@per_world
def floor_pyramid(world: WorldSpec) -> tuple[FloorLevel, ...]:
    """The floor of ``world`` at 1, 2, 4, 8 cm per texel (read-only arrays; a few MB whatever
    the arena's size)."""
    n = int(round(TILE / BASE_RES))
    tile = _mottled_tile(n)
    levels = []
    for i in range(LEVELS):
        if i:
            tile = _down(tile)
        tile.setflags(write=False)
        res, off = BASE_RES * 2**i, 0.5 / 2**i
        patches = tuple(_patch(tile, res, off, m.number, m.x, m.y, m.yaw) for m in world.landmarks)
        twice = np.tile(tile, (2, 2))  # 2 x 2 periods: a downward view always fits
        twice.setflags(write=False)
        corners = np.array([_outline(p) for p in patches]).reshape(-1, 4, 3)
        levels.append(FloorLevel(twice, res, off, patches, corners, int(round(tile.mean()))))
    return tuple(levels)


def floor_level(pyramid: tuple[FloorLevel, ...], gsd: float, slack: float = 1.25
                ) -> FloorLevel:
    """The coarsest level whose resolution is still at or below the ground sample distance
    ``gsd`` [m/px] times ``slack``."""
    chosen = pyramid[0]
    for level in pyramid:
        if level.res <= gsd * slack:
            chosen = level
    return chosen


_HALF = np.diag([0.5, 0.5, 1.0])  # pyrUp puts source pixel i at output pixel 2 i


def draw_floor(world: WorldSpec, img_from_world: np.ndarray, size: tuple[int, int],
               gsd: float, centre: tuple[float, float], clock: StageClock | None = None
               ) -> np.ndarray:
    """The floor (grey uint8, ``size`` = (width, height)) under the homography
    ``img_from_world`` (arena plane -> pixels), ground sample distance ``gsd`` [m/px]; ``centre``
    [m] is a floor point in view (the tile is shifted by whole periods to lie there). Every pixel
    is drawn as floor: the caller paints what lies beyond the walls or the horizon.

    The concrete and the grid hold nothing finer than the grid's 2 cm lines, so they are warped
    at half the resolution and doubled with ``cv2.pyrUp`` (a quarter of the pixels to sample);
    the stickers are then warped at full resolution over them. ``clock``: stage timings."""
    w, h = size
    pyramid = floor_pyramid(world)
    small = _tile_view(floor_level(pyramid, 2 * gsd, TILE_SLACK), _HALF @ img_from_world,
                       ((w + 1) // 2, (h + 1) // 2), centre)
    if clock:
        clock.mark("tile_warp")
    img = cv2.pyrUp(small, dstsize=(w, h))
    if clock:
        clock.mark("tile_pyrup")
    level = floor_level(pyramid, gsd)
    if level.patches:
        _draw_patches(img, level, img_from_world)
    if clock:
        clock.mark("stickers")
    return img


def _tile_view(level: FloorLevel, img_from_world: np.ndarray, size: tuple[int, int],
               centre: tuple[float, float]) -> np.ndarray:
    res, off, n = level.res, level.off, level.period
    # texel (col, row) = ((x + TILE/2) / res - off, (TILE/2 - y) / res - off) before the shift
    # by whole periods that puts ``centre`` in the middle period of the stored 2 x 2
    col0 = TILE / 2 / res - off
    col0 -= math.floor((centre[0] / res + col0) / n - 0.5) * n
    row0 = TILE / 2 / res - off
    row0 -= math.floor((row0 - centre[1] / res) / n - 0.5) * n
    world_from_tex = np.array([[res, 0.0, -col0 * res], [0.0, -res, row0 * res], [0, 0, 1]])
    return cv2.warpPerspective(level.image, img_from_world @ world_from_tex, size,
                               flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                               borderValue=level.mean)


NEAR_W = 0.05  # [m] patches are cut where they come nearer the camera's plane than this


def _front_box(corners: np.ndarray) -> tuple[float, float, float, float] | None:
    """Pixel bounding box (u0, u1, v0, v1) of the part of a patch outline (4, 3) homogeneous
    pixels in front of the camera: the outline cut at w = NEAR_W (for a camera, w is the depth
    along its axis, and a plane maps linearly to homogeneous pixels)."""
    kept = []
    for a, b in zip(corners, np.roll(corners, -1, axis=0), strict=True):
        if a[2] >= NEAR_W:
            kept.append(a)
        if (a[2] >= NEAR_W) != (b[2] >= NEAR_W):
            kept.append(a + (NEAR_W - a[2]) / (b[2] - a[2]) * (b - a))
    if len(kept) < 3:
        return None
    pts = np.array(kept)
    u, v = pts[:, 0] / pts[:, 2], pts[:, 1] / pts[:, 2]
    return u.min(), u.max(), v.min(), v.max()


def _draw_patches(img: np.ndarray, level: FloorLevel, img_from_world: np.ndarray) -> None:
    """Warp the sticker patches that fall in ``img`` over it (texels outside a patch are left
    untouched), each into the bounding box of its outline's part in front of the camera."""
    h, w = img.shape[:2]
    p = level.corners @ img_from_world.T  # (k, 4, 3) homogeneous pixels
    z = p[..., 2]
    zmin = z.min(axis=1)
    zsafe = np.where(z > NEAR_W, z, NEAR_W)[..., None]
    uv = p[..., :2] / zsafe
    lo, hi = uv.min(axis=1), uv.max(axis=1)  # (k, 2) each
    # wholly in front and off the image: nothing to warp (most stickers of a downward view)
    near = np.flatnonzero((z.max(axis=1) > NEAR_W) & (
        (zmin <= NEAR_W) | ((hi > -1).all(axis=1) & (lo < (w, h)).all(axis=1))))
    for i in near.tolist():
        if zmin[i] > NEAR_W:
            (u0, v0), (u1, v1) = lo[i].tolist(), hi[i].tolist()
        else:
            box = _front_box(p[i])
            if box is None:
                continue
            u0, u1, v0, v1 = box
        x0, x1 = max(0, math.floor(u0)), min(w, math.ceil(u1) + 1)
        y0, y1 = max(0, math.floor(v0)), min(h, math.ceil(v1) + 1)
        if x1 <= x0 or y1 <= y0:
            continue
        patch = level.patches[i]
        m = img_from_world @ patch.world_from_tex
        m[0] -= x0 * m[2]
        m[1] -= y0 * m[2]
        cv2.warpPerspective(patch.image, m, (x1 - x0, y1 - y0), dst=img[y0:y1, x0:x1],
                            flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_TRANSPARENT)
