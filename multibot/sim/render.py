"""Top-down drawing of a world (``multibot sim --render FILE.png``) and of a run's state.

An orthographic view from above: the floor texture (``floor.py``) resampled to ``px_per_m``,
boxes with their heights, sticker labels, robot poses and optional trails. Arena frame: x east
(image right), y north (image up).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import cv2
import numpy as np

from multibot.domain.fleet import robot_type
from multibot.robots.interface import Pose
from multibot.sim.floor import OUTSIDE, draw_floor
from multibot.sim.world import WorldSpec

BOX_FILL = (70, 120, 185)
BOX_EDGE = (30, 60, 110)
UGV_COLOUR = (40, 160, 40)
UAV_COLOUR = (200, 90, 30)
TEXT = (20, 20, 20)


class TopView:
    """Pixel mapping of a top-down image of ``world`` at ``px_per_m``."""

    def __init__(self, world: WorldSpec, px_per_m: float = 40.0, margin: float = 1.0) -> None:
        self.world, self.scale, self.margin = world, px_per_m, margin
        self.half = world.half + margin
        self.size = int(round(2 * self.half * px_per_m))

    def px(self, x: float, y: float) -> tuple[int, int]:
        return (int(round((x + self.half) * self.scale)), int(round((self.half - y) * self.scale)))

    def pts(self, xy: np.ndarray) -> np.ndarray:
        out = np.empty_like(xy)
        out[:, 0] = (xy[:, 0] + self.half) * self.scale
        out[:, 1] = (self.half - xy[:, 1]) * self.scale
        return np.round(out).astype(np.int32)


OUTSIDE_BAND = 0.3  # [m] of the floor beyond the walls drawn (then white)


def _background(view: TopView) -> np.ndarray:
    """The floor at the texture level just finer than the output, with a band beyond the
    walls in the outside colour and white further out."""
    img_from_world = np.array([[view.scale, 0, view.half * view.scale - 0.5],
                               [0, -view.scale, view.half * view.scale - 0.5], [0, 0, 1]])
    grey = draw_floor(view.world, img_from_world, (view.size, view.size), 1.0 / view.scale,
                      (0.0, 0.0))
    img = cv2.cvtColor(grey, cv2.COLOR_GRAY2BGR)
    outer = np.full_like(img, 255)
    h = view.world.half
    for half, colour in ((h + OUTSIDE_BAND, OUTSIDE), (h, None)):
        (u0, v0), (u1, v1) = view.px(-half, half), view.px(half, -half)
        if colour is None:
            outer[v0:v1, u0:u1] = img[v0:v1, u0:u1]
        else:
            cv2.rectangle(outer, (u0, v0), (u1 - 1, v1 - 1), colour, -1)
    return outer


def render_map(world: WorldSpec, *, px_per_m: float = 40.0,
               poses: Mapping[str, Pose] | None = None,
               trails: Mapping[str, Iterable[tuple[float, float]]] | None = None,
               title: str | None = None) -> np.ndarray:
    """The world from above as a BGR image; ``poses`` default to the robots' starts."""
    view = TopView(world, px_per_m)
    img = _background(view)
    font, s = cv2.FONT_HERSHEY_SIMPLEX, px_per_m / 40.0
    for box in world.obstacles:
        pts = view.pts(box.corners())
        cv2.fillPoly(img, [pts], BOX_FILL, cv2.LINE_AA)
        cv2.polylines(img, [pts], True, BOX_EDGE, max(1, int(2 * s)), cv2.LINE_AA)
        cv2.putText(img, f"{box.height:.1f}m", view.px(box.x - 0.35, box.y - 0.1), font,
                    0.35 * s, (255, 255, 255), 1, cv2.LINE_AA)
    for mark in world.landmarks:
        u, v = view.px(mark.x + 0.5, mark.y + 0.5)
        cv2.putText(img, str(mark.number), (u, v), font, 0.6 * s, (0, 0, 200), max(1, int(2 * s)),
                    cv2.LINE_AA)
    for name, trail in (trails or {}).items():
        xy = np.array(list(trail), float)
        if len(xy) > 1:
            colour = UAV_COLOUR if robot_type(name) == "uav" else UGV_COLOUR
            cv2.polylines(img, [view.pts(xy)], False, colour, max(1, int(s)), cv2.LINE_AA)
    if poses is None:
        poses = {r.name: Pose(r.x, r.y, 0.0, yaw=r.yaw) for r in world.robots}
    for name, pose in poses.items():
        _draw_robot(img, view, name, pose, s)
    for k in range(-int(world.half), int(world.half) + 1, 5):
        cv2.putText(img, str(k), view.px(k - 0.1, -world.half - 0.6), font, 0.4 * s, TEXT, 1,
                    cv2.LINE_AA)
        cv2.putText(img, str(k), view.px(-world.half - 0.9, k - 0.1), font, 0.4 * s, TEXT, 1,
                    cv2.LINE_AA)
    if title:
        cv2.putText(img, title, (8, int(18 * s)), font, 0.5 * s, TEXT, 1, cv2.LINE_AA)
    return img


def _draw_robot(img: np.ndarray, view: TopView, name: str, pose: Pose, s: float) -> None:
    c, sn = np.cos(pose.yaw), np.sin(pose.yaw)
    centre = view.px(pose.x, pose.y)
    tip = view.px(pose.x + 0.6 * c, pose.y + 0.6 * sn)
    if robot_type(name) == "ugv":
        local = np.array([[-0.35, -0.25], [0.35, -0.25], [0.35, 0.25], [-0.35, 0.25]])
        rot = np.array([[c, -sn], [sn, c]])
        pts = view.pts(local @ rot.T + (pose.x, pose.y))
        cv2.fillPoly(img, [pts], UGV_COLOUR, cv2.LINE_AA)
        colour = UGV_COLOUR
    else:
        r = max(3, int(0.3 * view.scale))
        cv2.circle(img, centre, r, UAV_COLOUR, max(1, int(2 * s)), cv2.LINE_AA)
        cv2.line(img, (centre[0] - r, centre[1]), (centre[0] + r, centre[1]), UAV_COLOUR, 1)
        cv2.line(img, (centre[0], centre[1] - r), (centre[0], centre[1] + r), UAV_COLOUR, 1)
        colour = UAV_COLOUR
    cv2.line(img, centre, tip, colour, max(1, int(2 * s)), cv2.LINE_AA)
    cv2.putText(img, name, (centre[0] + 8, centre[1] - 8), cv2.FONT_HERSHEY_SIMPLEX, 0.45 * s,
                colour, 1, cv2.LINE_AA)


def write_png(path: str, image: np.ndarray) -> None:
    """Write ``image`` as PNG; OSError with the path if it cannot be written."""
    if not cv2.imwrite(str(path), image):
        raise OSError(f"could not write {path}")
