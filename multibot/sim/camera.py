"""Pinhole cameras over the arena: the UAV's downward camera and the UGV's front camera.

Rendering is vectorised (OpenCV), never per pixel in Python, and in grey (``render_grey``):
the frame is the luma ``cv2.cvtColor(..., COLOR_BGR2GRAY)`` gives of the colour frame, which is
what the digit detector reads; the coloured polygons are kept aside (``GreyFrame.paints``) and
painted over the grey frame only when a reader asks for colour (``GreyFrame.colour``):

1. the floor (``floor.py``: a periodic concrete-and-grid tile and one patch per sticker) is the
   plane z = 0, so its image is one homography ``H = K [r1 r2 t]`` of the arena plane (Hartley
   & Zisserman, *Multiple View Geometry*, §8.1.1), applied with ``cv2.warpPerspective`` to the
   tile and to the stickers in view; the texture level is picked from a mipmap pyramid by the
   ground sample distance, so stickers stay crisp and unaliased from 1 m to 10 m altitude;
   what lies beyond the walls is filled over it (looking down: one half-plane per wall);
2. above the horizon (front camera) the sky is filled;
3. boxes and walls are drawn face by face (painter's order, far to near, back faces culled,
   faces clipped in 3D at the near plane, then in the image to a rectangle a little larger
   than the image, Sutherland-Hodgman) with ``cv2.fillConvexPoly``, in grey without
   anti-aliasing (the stickers, which the detector reads, keep their filtering);
4. noise is added to the one grey channel with the std the detector saw of colour noise.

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
from multibot.sim.floor import OUTSIDE, StageClock, draw_floor, per_world
from multibot.sim.world import WALL_HEIGHT, Box, WorldSpec

Paint = tuple[np.ndarray, tuple[int, int, int]]  # a polygon (int32 [1/16 px]) and its BGR colour


@lru_cache(maxsize=1024)
def luma(colour: tuple[int, int, int]) -> int:
    """The grey ``cv2.cvtColor(..., COLOR_BGR2GRAY)`` makes of a BGR colour (cached)."""
    return int(cv2.cvtColor(np.array([[colour]], np.uint8), cv2.COLOR_BGR2GRAY)[0, 0])


SKY = (235, 206, 170)  # BGR
BOX_TOP = (70, 120, 185)
WALL_TOP = (150, 150, 150)
OUTSIDE_GREY, SKY_GREY = luma(OUTSIDE), luma(SKY)
NEAR = 0.05  # [m] near clipping plane
MIN_LENS_HEIGHT = 0.1  # [m]
SCREEN_MARGIN = 64.0  # [px] faces are clipped to the image grown by this margin on each side
FAST_LIMIT = 8.0  # faces within this many image sizes of the origin are filled unclipped
FACE_LINE = cv2.LINE_8  # grey box faces: no anti-aliasing (the detector reads the stickers)


# --------------------------------------------------------------------------- geometry helpers
def _clip_list(pts: list[list[float]], dist: list[float]) -> list[list[float]]:
    """Sutherland-Hodgman on a small polygon (plain floats: a few vertices, where NumPy's
    per-call cost dominates): keep the part where the signed distance ``dist`` is >= 0."""
    out = []
    n = len(pts)
    for i in range(n):
        j = (i + 1) % n
        if dist[i] >= 0:
            out.append(pts[i])
        if (dist[i] >= 0) != (dist[j] >= 0):
            t = dist[i] / (dist[i] - dist[j])
            out.append([a + t * (b - a) for a, b in zip(pts[i], pts[j], strict=True)])
    return out


def _clip_poly(poly: np.ndarray, normal: np.ndarray, offset: float) -> np.ndarray:
    """Sutherland-Hodgman: keep the part of a convex polygon where ``poly @ normal >= offset``."""
    d = (poly @ normal - offset).tolist()
    if min(d) >= 0:
        return poly
    if max(d) < 0:
        return poly[:0]
    return np.array(_clip_list(poly.tolist(), d))


def _clip_screen(pix: np.ndarray, lo_u: float, hi_u: float, lo_v: float, hi_v: float
                 ) -> np.ndarray:
    """Clip a convex image polygon (n, 2) [px] to the rectangle [lo_u, hi_u] x [lo_v, hi_v]."""
    pts = pix.tolist()
    for axis, sign, bound in ((0, 1.0, lo_u), (0, -1.0, hi_u), (1, 1.0, lo_v), (1, -1.0, hi_v)):
        d = [sign * (p[axis] - bound) for p in pts]
        if min(d) < 0:
            pts = _clip_list(pts, d)
            if len(pts) < 3:
                return pix[:0]
    return np.array(pts)


_FACES = np.array([(4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)])
_SHADE = np.array([1.0, 0.62, 0.75, 0.55, 0.85])  # top, then the four sides


def wall_boxes(world: WorldSpec, thickness: float = 0.2) -> tuple[Box, ...]:
    """The four arena walls as boxes just outside the floor."""
    h, t, s, z = world.half, thickness, world.size + 2 * thickness, WALL_HEIGHT
    return (Box(0.0, h + t / 2, s, t, 0.0, z), Box(0.0, -h - t / 2, s, t, 0.0, z),
            Box(h + t / 2, 0.0, t, s, 0.0, z), Box(-h - t / 2, 0.0, t, s, 0.0, z))


@dataclass(frozen=True)
class BoxSet:
    """Boxes as vertex and face arrays, ready for vectorised projection."""

    verts: np.ndarray  # (n, 8, 3) [m] base corners, then top corners
    normals: np.ndarray  # (n, 5, 3) outward face normals (top, then the four sides)
    offsets: np.ndarray  # (n, 5) normal . (a vertex of the face): a point p sees the face
    #                      when normal . p > offset
    centres: np.ndarray  # (n, 3) [m]
    radii: np.ndarray  # (n,) [m] sphere about each
    colours: tuple[tuple[tuple[int, int, int], ...], ...]  # BGR per box and face, shaded
    greys: tuple[tuple[int, ...], ...]  # the luma of each of those colours


def box_set(items: Iterable[tuple[Box, tuple[int, int, int]]]) -> BoxSet:
    verts: list[np.ndarray] = []
    colours: list[tuple[tuple[int, int, int], ...]] = []
    centres: list[tuple[float, float, float]] = []
    radii: list[float] = []
    for box, colour in items:
        base = box.corners()
        verts.append(np.vstack([np.column_stack([base, np.zeros(4)]),
                                np.column_stack([base, np.full(4, box.height)])]))
        colours.append(tuple((int(b), int(g), int(r)) for b, g, r in np.outer(_SHADE, colour)))
        centres.append((box.x, box.y, box.height / 2))
        radii.append(math.hypot(box.radius, box.height / 2))
    if not verts:
        return BoxSet(np.zeros((0, 8, 3)), np.zeros((0, 5, 3)), np.zeros((0, 5)),
                      np.zeros((0, 3)), np.zeros(0), (), ())
    v = np.array(verts)
    f = v[:, _FACES]
    normals = np.cross(f[:, :, 1] - f[:, :, 0], f[:, :, 2] - f[:, :, 0])
    offsets = np.einsum("nfk,nfk->nf", normals, f[:, :, 0])
    return BoxSet(v, normals, offsets, np.array(centres, float), np.array(radii),
                  tuple(colours), tuple(tuple(luma(c) for c in faces) for faces in colours))


@lru_cache(maxsize=32)
def _moving_boxes(items: tuple[tuple[Box, tuple[int, int, int]], ...]) -> BoxSet:
    """``box_set`` of moving objects, cached (a parked UGV is drawn every frame)."""
    return box_set(items)


def _joined(sets: list[BoxSet]) -> BoxSet:
    def cat(name: str) -> np.ndarray:
        return np.concatenate([getattr(b, name) for b in sets])

    return BoxSet(cat("verts"), cat("normals"), cat("offsets"), cat("centres"), cat("radii"),
                  tuple(c for b in sets for c in b.colours),
                  tuple(g for b in sets for g in b.greys))


@per_world
def world_boxes(world: WorldSpec) -> BoxSet:
    """The obstacles and the walls of ``world`` (cached per world)."""
    return box_set([(b, BOX_TOP) for b in world.obstacles] +
                   [(b, WALL_TOP) for b in wall_boxes(world)])


@lru_cache(maxsize=16)
def _side_planes(info: CameraInfo) -> np.ndarray:
    """Unit inward normals (4, 3) of the view's four side planes, in camera coordinates."""
    w, h = info.width, info.height
    planes = np.array([[info.fx, 0.0, info.cx], [-info.fx, 0.0, w - info.cx],
                       [0.0, info.fy, info.cy], [0.0, -info.fy, h - info.cy]])
    planes /= np.linalg.norm(planes, axis=1)[:, None]
    planes.setflags(write=False)
    return planes


def box_may_be_seen(box: Box, pose: Pose, info: CameraInfo) -> bool:
    """Whether any part of ``box`` can be in the image of a camera at robot ``pose``
    (conservative: its bounding sphere is not wholly outside one of the view's side planes)."""
    r_wc, t_wc = camera_pose(info, pose)
    half = box.height / 2
    rel = (np.array([box.x, box.y, half]) - t_wc) @ r_wc  # centre in camera coordinates
    return bool((_side_planes(info) @ rel).min() > -math.hypot(box.radius, half))


def _draw_boxes(img: np.ndarray, sets: list[BoxSet], r_wc: np.ndarray, t_wc: np.ndarray,
                info: CameraInfo, paints: list[Paint]) -> None:
    """Painter's algorithm over box faces, filled in grey (their colours kept in ``paints``):
    cull boxes outside the view and back faces, project the boxes' eight vertices in one
    product, clip at the near plane only the faces that cross it."""
    sets = [b for b in sets if len(b.verts)]
    if not sets:
        return
    b = sets[0] if len(sets) == 1 else _joined(sets)
    # boxes whose bounding sphere lies wholly outside the view's four side planes are culled
    # before any vertex is projected (most of a large arena's boxes)
    rel = b.centres - t_wc
    idx = np.flatnonzero((rel @ (r_wc @ _side_planes(info).T)).min(axis=1) > -b.radii)
    if not len(idx):
        return
    visible = b.normals[idx] @ t_wc > b.offsets[idx]  # (m, 5) faces turned to the camera
    cam = (b.verts[idx] - t_wc) @ r_wc  # (m, 8, 3) camera coordinates
    z = cam[..., 2]
    lo_u, hi_u = -SCREEN_MARGIN, info.width + SCREEN_MARGIN
    lo_v, hi_v = -SCREEN_MARGIN, info.height + SCREEN_MARGIN
    lim = FAST_LIMIT * max(info.width, info.height)
    scale, offset = _pixel_scale(info)
    if z.min() > NEAR:  # every vertex in front (a downward view): one projection for all
        uv = cam[..., :2] / z[..., None] * scale + offset  # (m, 8, 2)
        face_uv = uv[:, _FACES]  # (m, 5, 4, 2)
        # bounds as (max u, max v, -min u, -min v): "outside a rectangle" is one comparison
        reach = np.concatenate([face_uv.max(axis=2), -face_uv.min(axis=2)], axis=2)
        keep = visible & (reach >= (lo_u, lo_v, -hi_u, -hi_v)).all(axis=2)
        front = None
    else:
        front = z > NEAR
        uv = cam[..., :2] / np.where(front, z, NEAR)[..., None] * scale + offset
        face_uv = uv[:, _FACES]
        face_front = front[:, _FACES]  # (m, 5, 4)
        all_in = face_front.all(axis=2)
        reach = np.concatenate([face_uv.max(axis=2), -face_uv.min(axis=2)], axis=2)
        off_screen = all_in & (reach < (lo_u, lo_v, -hi_u, -hi_v)).any(axis=2)
        keep = visible & face_front.any(axis=2) & ~off_screen
    near_rel = rel[idx]
    order = np.argsort(-(near_rel * near_rel).sum(axis=1), kind="stable")
    rows, cols = np.nonzero(keep[order])  # far to near, faces in their order within a box
    if not len(rows):
        return
    boxes = order[rows]
    # faces with every vertex in front and within +-FAST_LIMIT of the image are drawn from the
    # one projection (exact: OpenCV fills them as they are); the others are clipped exactly
    # (near plane in 3D, then the image grown by SCREEN_MARGIN) instead of clamping vertices
    fast = np.asarray((reach[boxes, cols] <= lim).all(axis=1))
    if front is not None:
        fast &= all_in[boxes, cols]
    uv16 = np.round(np.clip(face_uv[boxes, cols], -lim, lim) * 16).astype(np.int32)
    greys, colours = b.greys, b.colours
    for n, (i, f, j, quick) in enumerate(zip(boxes.tolist(), cols.tolist(), idx[boxes].tolist(),
                                             fast.tolist(), strict=True)):
        if quick:
            pts = uv16[n]
        else:
            poly = cam[i, _FACES[f]]
            if front is not None and not front[i, _FACES[f]].all():
                poly = _clip_poly(poly, _Z_AXIS, NEAR)
            if len(poly) < 3:
                continue
            pix = _clip_screen(poly[:, :2] / poly[:, 2:3] * scale + offset, lo_u, hi_u, lo_v,
                               hi_v)
            if len(pix) < 3:
                continue
            pts = np.round(pix * 16).astype(np.int32)
        cv2.fillConvexPoly(img, pts, greys[j][f], FACE_LINE, 4)
        paints.append((pts, colours[j][f]))


_Z_AXIS = np.array([0.0, 0.0, 1.0])
_Z_AXIS.setflags(write=False)


@lru_cache(maxsize=16)
def _pixel_scale(info: CameraInfo) -> tuple[np.ndarray, np.ndarray]:
    """(fx, fy) and (cx, cy): camera (x / z, y / z) to pixels."""
    scale, offset = np.array([info.fx, info.fy]), np.array([info.cx, info.cy])
    scale.setflags(write=False)
    offset.setflags(write=False)
    return scale, offset


def _floor_centre(r_wc: np.ndarray, t_wc: np.ndarray, kinv: np.ndarray,
                  info: CameraInfo) -> tuple[float, float]:
    """The floor point seen at the image centre, or under the lens if that ray misses it."""
    ray = r_wc @ kinv @ np.array([info.cx, info.cy, 1.0])
    if ray[2] < -1e-3:
        t = t_wc[2] / -ray[2]
        return float(t_wc[0] + t * ray[0]), float(t_wc[1] + t * ray[1])
    return float(t_wc[0]), float(t_wc[1])


OUTSIDE_REACH = 1e4  # [m] the plane beyond the walls, as far as any camera sees


def _fill_outside(img: np.ndarray, world: WorldSpec, r_wc: np.ndarray, t_wc: np.ndarray,
                  kinv: np.ndarray, info: CameraInfo, paints: list[Paint]) -> None:
    """Paint the floor beyond the walls in ``OUTSIDE``. Looking down (every image corner sees
    the floor in front of the lens), a pixel sees beyond the wall x = h exactly where its ray
    d satisfies t_z d_x + (h - t_x) d_z > 0 (d_z < 0), a half-plane of the image since
    d = R K^-1 (u, v, 1): each wall's half-plane, cut to the image, is filled. Otherwise four
    bands around the arena square, reaching ``OUTSIDE_REACH``, are clipped in 3D at the near
    plane and then to the image grown by SCREEN_MARGIN."""
    h = world.half
    tx, ty, tz = t_wc.tolist()
    if tz < WALL_HEIGHT and abs(tx) < h and abs(ty) < h:
        return  # a lens inside the arena below the walls' top never sees past them
    w_px, h_px = info.width, info.height
    m = (r_wc @ kinv).tolist()  # pixel (u, v, 1) -> ray in the arena frame
    corners = [[-0.5, -0.5], [w_px - 0.5, -0.5], [w_px - 0.5, h_px - 0.5], [-0.5, h_px - 0.5]]
    mz = m[2]
    if max(mz[0] * u + mz[1] * v + mz[2] for u, v in corners) >= -1e-6:
        _fill_outside_bands(img, h, r_wc, t_wc, info, paints)
        return
    for axis, sign in ((0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)):
        along, t_along = m[axis], (tx, ty)[axis]
        a, b, c = (sign * tz * p + (h - sign * t_along) * q for p, q in zip(along, mz,
                                                                             strict=True))
        dist = [a * u + b * v + c for u, v in corners]
        if max(dist) <= 0:
            continue  # this wall's far side is out of view
        poly = corners if min(dist) >= 0 else _clip_list(corners, dist)
        if len(poly) >= 3:
            pts = np.round(np.array(poly) * 16).astype(np.int32)
            cv2.fillConvexPoly(img, pts, OUTSIDE_GREY, cv2.LINE_8, 4)
            paints.append((pts, OUTSIDE))


def _fill_outside_bands(img: np.ndarray, h: float, r_wc: np.ndarray, t_wc: np.ndarray,
                        info: CameraInfo, paints: list[Paint]) -> None:
    """``_fill_outside`` for a view that does not see the floor at every image corner."""
    w_px, h_px = info.width, info.height
    r = OUTSIDE_REACH
    bands = ((-r, h, r, r), (-r, -r, r, -h), (h, -h, r, h), (-r, -h, -h, h))
    k = intrinsics(info)
    for x0, y0, x1, y1 in bands:
        quad = np.array([[x0, y0, 0.0], [x1, y0, 0.0], [x1, y1, 0.0], [x0, y1, 0.0]])
        poly = _clip_poly((quad - t_wc) @ r_wc, _Z_AXIS, NEAR)
        if len(poly) < 3:
            continue
        pix = _clip_screen((poly @ k.T)[:, :2] / poly[:, 2:3], -SCREEN_MARGIN,
                           w_px + SCREEN_MARGIN, -SCREEN_MARGIN, h_px + SCREEN_MARGIN)
        if len(pix) >= 3:
            pts = np.round(pix * 16).astype(np.int32)
            cv2.fillConvexPoly(img, pts, OUTSIDE_GREY, cv2.LINE_AA, 4)
            paints.append((pts, OUTSIDE))


def _fill_sky(img: np.ndarray, r_wc: np.ndarray, kinv: np.ndarray, info: CameraInfo,
              paints: list[Paint]) -> None:
    """Paint pixels whose ray points above the horizon (ray z >= 0) with the sky colour."""
    a, b, c = (r_wc[2] @ kinv).tolist()  # ray_z(u, v) = a u + b v + c
    w, h = info.width, info.height
    if max(a * u + b * v for u in (-0.5, w - 0.5) for v in (-0.5, h - 0.5)) < -c - 1e-9:
        return  # every corner, so every pixel, looks below the horizon
    rect = np.array([[0, 0], [w, 0], [w, h], [0, h]], float) - 0.5
    # keep the part of the image where a u + b v >= -c - eps, i.e. ray_z >= -eps
    sky = _clip_poly(rect, np.array([a, b]), -c - 1e-9)
    if len(sky) >= 3:
        pts = np.round(sky * 16).astype(np.int32)
        cv2.fillConvexPoly(img, pts, SKY_GREY, cv2.LINE_AA, 4)
        paints.append((pts, SKY))


@lru_cache(maxsize=16)
def _camera_constants(info: CameraInfo) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """K, K^-1 and the two pixels (3, 2 homogeneous columns: the image centre and the centre
    of its lower half) whose rays set the ground sample distance (read-only)."""
    k = intrinsics(info)
    kinv = np.array([[1 / info.fx, 0.0, -info.cx / info.fx], [0.0, 1 / info.fy, -info.cy / info.fy],
                     [0.0, 0.0, 1.0]])
    pixels = np.array([[info.cx, info.cx], [info.cy, info.cy + info.height / 4], [1.0, 1.0]])
    for a in (k, kinv, pixels):
        a.setflags(write=False)
    return k, kinv, pixels


@dataclass(frozen=True)
class GreyFrame:
    """A rendered frame: ``grey`` (h, w) uint8, what the digit detector reads, and the coloured
    polygons (beyond the walls, sky, box faces) painted over it in grey, in drawing order, so
    that ``colour`` makes the BGR frame from it (or from a noisy copy) only when asked."""

    grey: np.ndarray
    paints: tuple[Paint, ...]

    def colour(self, grey: np.ndarray | None = None) -> np.ndarray:
        """The BGR frame: ``grey`` (default: this frame's) as BGR, the paints in colour over it
        (their own pixels noise-free)."""
        img = cv2.cvtColor(self.grey if grey is None else grey, cv2.COLOR_GRAY2BGR)
        for pts, colour in self.paints:
            cv2.fillConvexPoly(img, pts, colour, cv2.LINE_AA, 4)
        return img


def render_grey(world: WorldSpec, pose: Pose, info: CameraInfo, *,
                extra_boxes: Iterable[tuple[Box, tuple[int, int, int]]] = (),
                noise: float = 0.0, blur: float = 0.0,
                rng: np.random.Generator | None = None,
                stages: dict[str, float] | None = None) -> GreyFrame:
    """The frame a camera at robot ``pose`` (true pose) sees, rendered in grey (the luma that
    ``cv2.cvtColor(..., COLOR_BGR2GRAY)`` gives of the colour frame) with the colours kept
    aside for ``GreyFrame.colour``.

    ``extra_boxes``: moving objects (e.g. the UGV) as (box, colour). ``noise``: std of additive
    Gaussian noise per colour channel [grey levels], added to the grey frame as the luma of
    such noise (``add_grey_noise``) from ``rng``; ``blur``: Gaussian blur sigma [px]. A lens
    never sits lower than ``MIN_LENS_HEIGHT`` (a landed UAV's camera is above its feet).
    ``stages``: if given, the CPU seconds of each stage are added to it (``multibot bench sim``).
    """
    clock = StageClock(stages) if stages is not None else None
    r_wc, t_wc = camera_pose(info, pose)
    t_wc[2] = max(t_wc[2], MIN_LENS_HEIGHT)
    k, kinv, gsd_pixels = _camera_constants(info)
    r_cw = r_wc.T
    ext = r_cw.copy()
    ext[:, 2] = -r_cw @ t_wc  # [r1 r2 t]: the arena plane z = 0 to camera coordinates
    # the finer ground sample distance of two rays (image centre, centre of the lower half)
    # picks the texture level
    gsd = math.inf
    for ray in ((r_wc @ kinv) @ gsd_pixels).T.tolist():
        norm = math.sqrt(ray[0] ** 2 + ray[1] ** 2 + ray[2] ** 2)
        down = -ray[2] / norm
        if down > 0.05:  # reaches the floor
            gsd = min(gsd, t_wc[2] / down / info.fx / max(down, 0.2))
    centre = _floor_centre(r_wc, t_wc, kinv, info)
    if clock:
        clock.mark("set_up")
    img = draw_floor(world, k @ ext, (info.width, info.height),
                     gsd if math.isfinite(gsd) else 1.0, centre, clock)
    paints: list[Paint] = []
    _fill_outside(img, world, r_wc, t_wc, kinv, info, paints)
    _fill_sky(img, r_wc, kinv, info, paints)
    if clock:
        clock.mark("outside_sky")
    extra = list(extra_boxes)
    _draw_boxes(img, [world_boxes(world), _moving_boxes(tuple(extra))] if extra
                else [world_boxes(world)],
                r_wc, t_wc, info, paints)
    if clock:
        clock.mark("boxes")
    if blur > 0:
        img = cv2.GaussianBlur(img, (0, 0), blur)
    if noise > 0:
        img = add_grey_noise(img, noise, rng if rng is not None else np.random.default_rng(0))
    if clock:
        clock.mark("blur_noise")
    return GreyFrame(img, tuple(paints))


def render(world: WorldSpec, pose: Pose, info: CameraInfo, *,
           extra_boxes: Iterable[tuple[Box, tuple[int, int, int]]] = (),
           noise: float = 0.0, blur: float = 0.0,
           rng: np.random.Generator | None = None) -> np.ndarray:
    """The BGR uint8 image (h, w, 3) that a camera at robot ``pose`` sees (true pose): the grey
    frame of ``render_grey`` in colour, then blurred (``blur`` [px]) and with Gaussian noise of
    std ``noise`` per channel from ``rng``."""
    img = render_grey(world, pose, info, extra_boxes=extra_boxes).colour()
    if blur > 0:
        img = cv2.GaussianBlur(img, (0, 0), blur)
    if noise > 0:
        img = add_noise(img, noise, rng if rng is not None else np.random.default_rng(0))
    return img


def render_downward(world: WorldSpec, pose: Pose, info: CameraInfo | None = None, *,
                    extra_boxes: Iterable[tuple[Box, tuple[int, int, int]]] = (),
                    noise: float = 0.0, blur: float = 0.0,
                    rng: np.random.Generator | None = None, colour: bool = True) -> np.ndarray:
    """What the UAV's downward camera sees from the true ``pose`` (a pure function): BGR, or
    with ``colour=False`` the grey frame the simulator gives the detector (``render_grey``)."""
    info = info or default_camera_info()
    if colour:
        return render(world, pose, info, extra_boxes=extra_boxes, noise=noise, blur=blur, rng=rng)
    return render_grey(world, pose, info, extra_boxes=extra_boxes, noise=noise, blur=blur,
                       rng=rng).grey


NOISE_DRAW = (4, 32, 32)  # a frame's noise window: one of 4096 offsets, drawn as three integers
NOISE_STEP = 101  # [samples] between neighbouring offsets (so two windows never nearly coincide)
NOISE_OFFSETS = math.prod(NOISE_DRAW)


@lru_cache(maxsize=8)
def _noise_bank(size: int, sigma: float) -> tuple[np.ndarray, np.ndarray]:
    """One flat field of Gaussian samples (std ``sigma``, rounded) long enough for ``size``
    samples at every offset, split into its positive and negative parts as uint8."""
    gen = np.random.default_rng(12345)
    field = np.round(gen.normal(0.0, sigma, size + NOISE_STEP * NOISE_OFFSETS))
    pos, neg = np.clip(field, 0, 255).astype(np.uint8), np.clip(-field, 0, 255).astype(np.uint8)
    pos.setflags(write=False)
    neg.setflags(write=False)
    return pos, neg


def add_noise(img: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """Additive Gaussian noise of std ``sigma`` (rounded to 0.05 grey levels), saturating.

    A frame's noise is a contiguous window of one pre-drawn flat field, at one of 4096 offsets
    chosen by ``rng`` (each sample independent of its neighbours, as the field's are): two
    saturating adds over contiguous memory per frame instead of a fresh Gaussian per pixel
    (~10x cheaper). ``rng`` gives three integers per frame, as before the field was flat, so
    streams that also draw poses (training and evaluation frames) are unchanged.
    """
    sigma = round(20.0 * float(sigma)) / 20.0
    if sigma <= 0:
        return img.copy()
    pos, neg = _noise_bank(img.size, sigma)
    k, dy, dx = (int(v) for v in rng.integers(0, NOISE_DRAW))
    start = NOISE_STEP * ((k * NOISE_DRAW[1] + dy) * NOISE_DRAW[2] + dx)
    window = slice(start, start + img.size)
    out = cv2.add(img, pos[window].reshape(img.shape))
    return cv2.subtract(out, neg[window].reshape(img.shape), dst=out)


# the std of the luma (cv2's BGR2GRAY weights) of independent noise of unit std per channel
LUMA_NOISE = math.sqrt(0.114**2 + 0.587**2 + 0.299**2)


def add_grey_noise(grey: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """Noise on a grey frame as the detector sees a colour frame with noise of std ``sigma``
    per channel after ``cv2.cvtColor(..., COLOR_BGR2GRAY)``: std ``sigma * LUMA_NOISE``
    (three integers from ``rng``, as ``add_noise``)."""
    return add_noise(grey, sigma * LUMA_NOISE, rng)
