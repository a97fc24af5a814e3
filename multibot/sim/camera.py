"""Pinhole cameras over the arena: the UAV's downward camera and the UGV's front camera.

Rendering is vectorised (OpenCV), never per pixel in Python:

1. the floor (texture, grid, stickers; ``floor.py``) is the plane z = 0, so its image is one
   homography of a pre-rendered floor texture: ``H = K [r1 r2 t] A^-1`` (Hartley & Zisserman,
   *Multiple View Geometry*, §8.1.1), applied with ``cv2.warpPerspective``; the texture level is
   picked from a mipmap pyramid by the ground sample distance, so stickers stay crisp and
   unaliased from 1 m to 10 m altitude;
2. above the horizon (front camera) the sky is filled;
3. boxes and walls are drawn face by face (painter's order, far to near, back faces culled,
   faces clipped in 3D at the near plane, then in the image to a rectangle a little larger
   than the image, Sutherland-Hodgman) with ``cv2.fillConvexPoly``.

The camera model is multibot/robots/camera.py (shared with the detector); conventions follow
``CameraInfo`` (multibot/robots/interface.py): camera x right, y down,
z along the optical axis; ``rotation_body`` maps camera axes into the body frame. The default
downward camera is 640 x 480 px with a 90 deg horizontal field of view (fx = fy = 320 px, 73.7 deg
vertical), mounted at the body origin looking along body -z, with the image's up = body forward.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from functools import lru_cache

import cv2
import numpy as np

from multibot.robots.camera import camera_pose, default_camera_info, intrinsics
from multibot.robots.interface import CameraInfo, Pose
from multibot.sim.floor import floor_level, floor_pyramid
from multibot.sim.world import WALL_HEIGHT, Box, WorldSpec

SKY = (235, 206, 170)  # BGR
BOX_TOP = (70, 120, 185)
WALL_TOP = (150, 150, 150)
NEAR = 0.05  # [m] near clipping plane
MIN_LENS_HEIGHT = 0.1  # [m]
SCREEN_MARGIN = 64.0  # [px] faces are clipped to the image grown by this margin on each side
FAST_LIMIT = 8.0  # faces within this many image sizes of the origin are filled unclipped


# --------------------------------------------------------------------------- geometry helpers
def _clip_poly(poly: np.ndarray, normal: np.ndarray, offset: float) -> np.ndarray:
    """Sutherland-Hodgman: keep the part of a convex polygon where ``poly @ normal >= offset``."""
    d = poly @ normal - offset
    if (d >= 0).all():
        return poly
    if (d < 0).all():
        return poly[:0]
    out = []
    n = len(poly)
    for i in range(n):
        j = (i + 1) % n
        if d[i] >= 0:
            out.append(poly[i])
        if (d[i] >= 0) != (d[j] >= 0):
            t = d[i] / (d[i] - d[j])
            out.append(poly[i] + t * (poly[j] - poly[i]))
    return np.array(out)


_UNIT_X, _UNIT_Y = np.array([1.0, 0.0]), np.array([0.0, 1.0])


def _clip_screen(pix: np.ndarray, lo_u: float, hi_u: float, lo_v: float, hi_v: float
                 ) -> np.ndarray:
    """Clip a convex image polygon (n, 2) [px] to the rectangle [lo_u, hi_u] x [lo_v, hi_v]."""
    for normal, offset in ((_UNIT_X, lo_u), (-_UNIT_X, -hi_u), (_UNIT_Y, lo_v), (-_UNIT_Y, -hi_v)):
        pix = _clip_poly(pix, normal, offset)
        if len(pix) < 3:
            return pix[:0]
    return pix


_FACES = np.array([(4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)])
_SHADE = np.array([1.0, 0.62, 0.75, 0.55, 0.85])  # top, then the four sides


def wall_boxes(world: WorldSpec, thickness: float = 0.2) -> tuple[Box, ...]:
    """The four arena walls as boxes just outside the floor."""
    h, t, s, z = world.half, thickness, world.size + 2 * thickness, WALL_HEIGHT
    return (Box(0.0, h + t / 2, s, t, 0.0, z), Box(0.0, -h - t / 2, s, t, 0.0, z),
            Box(h + t / 2, 0.0, t, s, 0.0, z), Box(-h - t / 2, 0.0, t, s, 0.0, z))


@dataclass(frozen=True)
class BoxSet:
    """Boxes as face arrays, ready for vectorised projection."""

    faces: np.ndarray  # (n, 5, 4, 3) [m] top and four sides, outward winding
    normals: np.ndarray  # (n, 5, 3) outward face normals
    centres: np.ndarray  # (n, 3) [m]
    colours: np.ndarray  # (n, 5, 3) BGR per face, shaded


def box_set(items: Iterable[tuple[Box, tuple[int, int, int]]]) -> BoxSet:
    faces, colours, centres = [], [], []
    for box, colour in items:
        base = box.corners()
        verts = np.vstack([np.column_stack([base, np.zeros(4)]),
                           np.column_stack([base, np.full(4, box.height)])])
        faces.append(verts[_FACES])
        colours.append(np.outer(_SHADE, colour))
        centres.append((box.x, box.y, box.height / 2))
    if not faces:
        empty = np.zeros((0, 5, 3))
        return BoxSet(np.zeros((0, 5, 4, 3)), empty, np.zeros((0, 3)), empty)
    f = np.array(faces)
    normals = np.cross(f[:, :, 1] - f[:, :, 0], f[:, :, 2] - f[:, :, 0])
    return BoxSet(f, normals, np.array(centres, float), np.array(colours))


@lru_cache(maxsize=8)
def world_boxes(world: WorldSpec) -> BoxSet:
    """The obstacles and the walls of ``world`` (cached per world)."""
    return box_set([(b, BOX_TOP) for b in world.obstacles] +
                   [(b, WALL_TOP) for b in wall_boxes(world)])


def _draw_boxes(img: np.ndarray, sets: list[BoxSet], r_wc: np.ndarray, t_wc: np.ndarray,
                info: CameraInfo) -> None:
    """Painter's algorithm over box faces: cull back faces and boxes outside the view, project
    all vertices in one product, clip at the near plane only the faces that cross it."""
    sets = [b for b in sets if len(b.faces)]
    if not sets:
        return
    faces = np.concatenate([b.faces for b in sets]) if len(sets) > 1 else sets[0].faces
    normals = np.concatenate([b.normals for b in sets]) if len(sets) > 1 else sets[0].normals
    centres = np.concatenate([b.centres for b in sets]) if len(sets) > 1 else sets[0].centres
    colours = np.concatenate([b.colours for b in sets]) if len(sets) > 1 else sets[0].colours
    k = intrinsics(info)
    cam = (faces - t_wc) @ r_wc  # (n, 5, 4, 3) camera coordinates
    visible = np.einsum("nfk,nfk->nf", normals, faces[:, :, 0] - t_wc) < 0
    z = cam[..., 2]
    front = z > NEAR
    with np.errstate(divide="ignore", invalid="ignore"):
        zs = np.where(front, z, NEAR)
        u = info.fx * cam[..., 0] / zs + info.cx
        v = info.fy * cam[..., 1] / zs + info.cy
    all_front = front.all(axis=(1, 2))
    out = all_front & ((u.max(axis=(1, 2)) < -1) | (u.min(axis=(1, 2)) > info.width) |
                       (v.max(axis=(1, 2)) < -1) | (v.min(axis=(1, 2)) > info.height))
    keep = visible & ~out[:, None] & front.any(axis=2)
    dist = np.linalg.norm(centres - t_wc, axis=1)
    # faces with every vertex in front and within +-FAST_LIMIT of the image are drawn from the
    # one projection (exact: OpenCV fills them as they are); the others are clipped exactly
    # (near plane in 3D, then the image grown by SCREEN_MARGIN) instead of clamping vertices
    lo_u, hi_u = -SCREEN_MARGIN, info.width + SCREEN_MARGIN
    lo_v, hi_v = -SCREEN_MARGIN, info.height + SCREEN_MARGIN
    lim = FAST_LIMIT * max(info.width, info.height)
    all_in = front.all(axis=2)
    inside = all_in & ((np.abs(u) <= lim) & (np.abs(v) <= lim)).all(axis=2)
    keep &= ~(all_in & ((u.max(axis=2) < lo_u) | (u.min(axis=2) > hi_u) |
                        (v.max(axis=2) < lo_v) | (v.min(axis=2) > hi_v)))
    uv16 = np.round(np.stack([np.where(inside[..., None], u, 0.0),
                              np.where(inside[..., None], v, 0.0)], -1) * 16).astype(np.int32)
    z_axis = np.array([0.0, 0.0, 1.0])
    for i in np.argsort(-dist, kind="stable"):
        for f in np.flatnonzero(keep[i]):
            col = tuple(int(c) for c in colours[i, f])
            if inside[i, f]:
                pts = uv16[i, f]
            else:
                poly = cam[i, f] if front[i, f].all() else _clip_poly(cam[i, f], z_axis, NEAR)
                if len(poly) < 3:
                    continue
                pix = _clip_screen((poly @ k.T)[:, :2] / poly[:, 2:3], lo_u, hi_u, lo_v, hi_v)
                if len(pix) < 3:
                    continue
                pts = np.round(pix * 16).astype(np.int32)
            cv2.fillConvexPoly(img, pts, col, cv2.LINE_AA, 4)


def _fill_sky(img: np.ndarray, r_wc: np.ndarray, info: CameraInfo) -> None:
    """Paint pixels whose ray points above the horizon (ray z >= 0) with the sky colour."""
    kinv = np.linalg.inv(intrinsics(info))
    a, b, c = r_wc[2] @ kinv  # ray_z(u, v) = a u + b v + c
    w, h = info.width, info.height
    rect = np.array([[0, 0], [w, 0], [w, h], [0, h]], float) - 0.5
    # keep the part of the image where a u + b v >= -c - eps, i.e. ray_z >= -eps
    sky = _clip_poly(rect, np.array([a, b]), -c - 1e-9)
    if len(sky) >= 3:
        cv2.fillConvexPoly(img, np.round(sky * 16).astype(np.int32), SKY, cv2.LINE_AA, 4)


def render(world: WorldSpec, pose: Pose, info: CameraInfo, *,
           extra_boxes: Iterable[tuple[Box, tuple[int, int, int]]] = (),
           noise: float = 0.0, blur: float = 0.0,
           rng: np.random.Generator | None = None) -> np.ndarray:
    """The image (h, w, 3) BGR uint8 that a camera at robot ``pose`` sees (true pose).

    ``extra_boxes``: moving objects (e.g. the UGV) as (box, colour). ``noise``: std of additive
    Gaussian pixel noise [grey levels] drawn from ``rng``; ``blur``: Gaussian blur sigma [px].
    A lens never sits lower than ``MIN_LENS_HEIGHT`` (a landed UAV's camera is above its feet).
    """
    r_wc, t_wc = camera_pose(info, pose)
    t_wc[2] = max(t_wc[2], MIN_LENS_HEIGHT)
    k = intrinsics(info)
    r_cw = r_wc.T
    ext = np.column_stack([r_cw[:, 0], r_cw[:, 1], -r_cw @ t_wc])
    # the finer ground sample distance of two rays (image centre, centre of the lower half)
    # picks the texture level
    kinv = np.linalg.inv(k)
    gsd = math.inf
    for v in (info.cy, info.cy + info.height / 4):
        ray = r_wc @ kinv @ np.array([info.cx, v, 1.0])
        ray /= np.linalg.norm(ray)
        if ray[2] < -0.05:  # reaches the floor
            depth = t_wc[2] / -ray[2]
            gsd = min(gsd, depth / info.fx / max(-ray[2], 0.2))
    level = floor_level(floor_pyramid(world), gsd if math.isfinite(gsd) else 1.0)
    texture, tex_from_world = level.image, level.tex_from_world
    m = k @ ext @ np.linalg.inv(tex_from_world)
    img = cv2.warpPerspective(texture, m, (info.width, info.height), flags=cv2.INTER_LINEAR,
                              borderMode=cv2.BORDER_CONSTANT, borderValue=level.outside)
    _fill_sky(img, r_wc, info)
    extra = list(extra_boxes)
    _draw_boxes(img, [world_boxes(world), box_set(extra)] if extra else [world_boxes(world)],
                r_wc, t_wc, info)
    if blur > 0:
        img = cv2.GaussianBlur(img, (0, 0), blur)
    if noise > 0:
        gen = rng if rng is not None else np.random.default_rng(0)
        img = add_noise(img, noise, gen)
    return img


def render_downward(world: WorldSpec, pose: Pose, info: CameraInfo | None = None, *,
                    extra_boxes: Iterable[tuple[Box, tuple[int, int, int]]] = (),
                    noise: float = 0.0, blur: float = 0.0,
                    rng: np.random.Generator | None = None) -> np.ndarray:
    """What the UAV's downward camera sees from the true ``pose`` (a pure function)."""
    return render(world, pose, info or default_camera_info(), extra_boxes=extra_boxes,
                  noise=noise, blur=blur, rng=rng)


NOISE_FIELDS = 4  # noise fields per (shape, sigma) ...
NOISE_SHIFT = 32  # ... each read at one of 32 x 32 offsets: 4096 distinct patterns


@lru_cache(maxsize=8)
def _noise_bank(shape: tuple[int, ...], sigma: float) -> tuple[tuple[np.ndarray, np.ndarray], ...]:
    gen = np.random.default_rng(12345)
    big = (shape[0] + NOISE_SHIFT, shape[1] + NOISE_SHIFT, *shape[2:])
    bank = []
    for _ in range(NOISE_FIELDS):
        field = np.round(gen.normal(0.0, sigma, big))
        bank.append((np.clip(field, 0, 255).astype(np.uint8),
                     np.clip(-field, 0, 255).astype(np.uint8)))
    return tuple(bank)


def add_noise(img: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """Additive Gaussian noise of std ``sigma`` (rounded to 0.5 grey levels), saturating.

    A frame's noise is a window of one of a few pre-drawn fields at a random offset chosen by
    ``rng``: two saturating adds per frame instead of a fresh Gaussian per pixel (~10x cheaper).
    """
    sigma = round(2.0 * float(sigma)) / 2.0
    if sigma <= 0:
        return img.copy()
    bank = _noise_bank(img.shape, sigma)
    k, dy, dx = (int(v) for v in rng.integers(0, (NOISE_FIELDS, NOISE_SHIFT, NOISE_SHIFT)))
    h, w = img.shape[:2]
    pos, neg = bank[k]
    return cv2.subtract(cv2.add(img, pos[dy:dy + h, dx:dx + w]), neg[dy:dy + h, dx:dx + w])
