"""The simulated world: a square walled arena, box obstacles, digit stickers and robot starts.

The arena of the paper's Gazebo scene (§3.1, Figure 8a): a square floor with walls, boxes that
block the UGV (the UAV flies over them) and nine digit stickers 1-9 lying on the floor at random
positions and orientations. A world is described in YAML (``load_world``) or generated from a
seed (``generate_world``, in ``worldgen``); ``WorldSpec.to_dict()`` is what ``multibot sim --json``
prints (shared/CONTRACT.md), plus each box's ``height``.

Frames as in multibot/robots/interface.py: metres, origin at the arena's centre, x east, y north,
yaw [rad] counter-clockwise from +x. A box is ``w`` long along its own x axis and ``h`` along its
own y axis, rotated by ``yaw`` about its centre.
"""

from __future__ import annotations

import difflib
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from multibot.core.errors import ConfigError
from multibot.robots.site import Site, check_size
from multibot.sim.stickers import DIGITS, STICKER_SIZE

WALL_HEIGHT = 0.6  # [m] height of the arena's walls (drawn by the cameras, seen by the LiDAR)
DEFAULT_ARENA = 20.0  # [m]
DEFAULT_BOX_HEIGHT = 1.0  # [m]
BOX_HEIGHT_MAX = 100.0  # [m]
BOXES_MAX = 1000
YAW_MAX = 1000.0  # [rad] |yaw| of anything (a typo, not an angle, beyond)
ROBOT_NAME = re.compile(r"[a-z][a-z0-9_]{0,31}")


@dataclass(frozen=True, slots=True)
class Box:
    """A rotated box obstacle: centre ``x``, ``y`` [m], sides ``w`` x ``h`` [m], ``yaw`` [rad]."""

    x: float
    y: float
    w: float
    h: float
    yaw: float = 0.0
    height: float = DEFAULT_BOX_HEIGHT  # [m]

    def corners(self) -> np.ndarray:
        """The four floor corners, counter-clockwise, shape (4, 2) [m]."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        local = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], float) * (self.w / 2, self.h / 2)
        rot = np.array([[c, -s], [s, c]])
        return local @ rot.T + (self.x, self.y)

    def local(self, x: np.ndarray | float, y: np.ndarray | float) -> tuple[Any, Any]:
        """World points expressed in the box frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx, dy = np.subtract(x, self.x), np.subtract(y, self.y)
        return c * dx + s * dy, -s * dx + c * dy

    def distance(self, x: np.ndarray | float, y: np.ndarray | float) -> Any:
        """Distance [m] from floor points to the box footprint (0 inside)."""
        lx, ly = self.local(x, y)
        ex = np.maximum(np.abs(lx) - self.w / 2, 0.0)
        ey = np.maximum(np.abs(ly) - self.h / 2, 0.0)
        return np.hypot(ex, ey)

    @property
    def radius(self) -> float:
        """Radius [m] of the circle around the footprint."""
        return math.hypot(self.w, self.h) / 2


@dataclass(frozen=True, slots=True)
class Landmark:
    """A digit sticker on the floor: its ``number`` 1-9, centre [m], ``yaw`` [rad] of its "up"."""

    number: int
    x: float
    y: float
    yaw: float = 0.0


@dataclass(frozen=True, slots=True)
class RobotStart:
    """Where a robot starts, on the floor [m], [rad]."""

    name: str
    x: float
    y: float
    yaw: float = 0.0


def _default_robots(size: float = DEFAULT_ARENA) -> tuple[RobotStart, ...]:
    """Starts in the south-west corner: UGV at (-0.4, -0.4) x size, the UAV's pad 1.2 m north."""
    c = round(-0.4 * size, 3)
    return (RobotStart("uav", c, round(c + 1.2, 3), 0.0), RobotStart("ugv", c, c, 0.0))


@dataclass(frozen=True, slots=True)
class WorldSpec:
    """A whole world. Frozen and hashable, so renderers can cache textures per world."""

    size: float = DEFAULT_ARENA  # [m] side of the square arena
    obstacles: tuple[Box, ...] = ()
    landmarks: tuple[Landmark, ...] = ()
    robots: tuple[RobotStart, ...] = field(default_factory=_default_robots)
    seed: int | None = None  # the seed it was generated from, if any

    @property
    def half(self) -> float:
        return self.size / 2

    @property
    def site(self) -> Site:
        """The site this world is: what the robot layer and the planner are sized from."""
        return Site(self.size)

    def start(self, name: str) -> RobotStart:
        for robot in self.robots:
            if robot.name == name:
                return robot
        raise KeyError(f"the world has no start for robot {name!r}")

    def landmark(self, number: int) -> Landmark:
        for mark in self.landmarks:
            if mark.number == number:
                return mark
        raise KeyError(f"the world has no sticker {number}")

    def to_dict(self) -> dict[str, Any]:
        """The world as ``multibot sim --json`` prints it (shared/CONTRACT.md)."""
        return {
            "arena": {"size": self.size},
            "obstacles": [{"x": b.x, "y": b.y, "w": b.w, "h": b.h, "yaw": b.yaw,
                           "height": b.height} for b in self.obstacles],
            "landmarks": [{"number": m.number, "x": m.x, "y": m.y, "yaw": m.yaw}
                          for m in self.landmarks],
            "robots": {r.name: {"x": r.x, "y": r.y, "yaw": r.yaw} for r in self.robots},
        }

    def to_json(self) -> str:
        """Canonical JSON text (sorted keys): byte-identical for the same world."""
        return json.dumps(self.to_dict(), sort_keys=True)

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.to_dict(), sort_keys=False)


# --------------------------------------------------------------------------- loading
_TOP_KEYS = ("arena", "obstacles", "landmarks", "robots")
_ARENA_KEYS = ("size",)
_BOX_KEYS = ("x", "y", "w", "h", "yaw", "height")
_MARK_KEYS = ("number", "x", "y", "yaw")
_START_KEYS = ("x", "y", "yaw")


def _check_keys(data: Any, allowed: tuple[str, ...], where: str,
                required: tuple[str, ...] = ()) -> dict[str, Any]:
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping, got {type(data).__name__}")
    for key in data:
        if key not in allowed:
            hint = difflib.get_close_matches(str(key), allowed, n=1)
            extra = f" (did you mean {hint[0]!r}?)" if hint else f" (allowed: {', '.join(allowed)})"
            raise ConfigError(f"{where}: unknown key {key!r}{extra}")
    for key in required:
        if key not in data:
            raise ConfigError(f"{where}: missing key {key!r}")
    return data


def _num(value: Any, where: str) -> float:
    try:
        ok = not isinstance(value, bool) and isinstance(value, int | float) and \
            math.isfinite(value)
    except OverflowError:  # an integer too large for a float
        ok = False
    if not ok:
        raise ConfigError(f"{where}: expected a finite number, got {str(value)[:40]}")
    return float(value)


def _items(data: Any, where: str) -> list[Any]:
    if data is None:
        return []
    if not isinstance(data, list):
        raise ConfigError(f"{where}: expected a list, got {type(data).__name__}")
    return data


def _check_yaw(yaw: float, where: str) -> float:
    if abs(yaw) > YAW_MAX:
        raise ConfigError(f"{where}: {yaw:g} rad is not an angle (|yaw| <= {YAW_MAX:g})")
    return yaw


def from_dict(data: Any) -> WorldSpec:
    """Build and check a world from its dict form; unknown keys are refused with a hint."""
    data = _check_keys(data, _TOP_KEYS, "world")
    arena = _check_keys(data.get("arena", {}), _ARENA_KEYS, "arena")
    size = check_size(arena.get("size", DEFAULT_ARENA), "arena.size")
    boxes: list[Box] = []
    for i, item in enumerate(_items(data.get("obstacles"), "obstacles")):
        where = f"obstacles[{i}]"
        d = _check_keys(item, _BOX_KEYS, where, required=("x", "y", "w", "h"))
        box = Box(*(_num(d.get(k, dflt), f"{where}.{k}") for k, dflt in
                    (("x", 0), ("y", 0), ("w", 0), ("h", 0), ("yaw", 0.0),
                     ("height", DEFAULT_BOX_HEIGHT))))
        if box.w <= 0 or box.h <= 0 or box.height <= 0:
            raise ConfigError(f"{where}: w, h and height must be positive")
        if max(abs(box.x), abs(box.y)) > size / 2:
            raise ConfigError(f"{where}: centre ({box.x:g}, {box.y:g}) is outside the arena")
        if max(box.w, box.h) > 2 * size or box.height > BOX_HEIGHT_MAX:
            raise ConfigError(f"{where}: {box.w:g} x {box.h:g} x {box.height:g} m is larger "
                              f"than the arena allows (sides <= {2 * size:g} m, height <= "
                              f"{BOX_HEIGHT_MAX:g} m)")
        _check_yaw(box.yaw, f"{where}.yaw")
        if len(boxes) >= BOXES_MAX:
            raise ConfigError(f"obstacles: more than {BOXES_MAX} boxes")
        boxes.append(box)
    marks = []
    for i, item in enumerate(_items(data.get("landmarks"), "landmarks")):
        where = f"landmarks[{i}]"
        d = _check_keys(item, _MARK_KEYS, where, required=("number", "x", "y"))
        number = d["number"]
        if isinstance(number, bool) or number not in DIGITS:
            raise ConfigError(f"{where}.number: {number!r} is not a digit 1-9")
        if any(m.number == number for m in marks):
            raise ConfigError(f"{where}.number: sticker {number} appears twice")
        marks.append(Landmark(int(number), _num(d["x"], f"{where}.x"), _num(d["y"], f"{where}.y"),
                              _check_yaw(_num(d.get("yaw", 0.0), f"{where}.yaw"),
                                         f"{where}.yaw")))
    robots_data = data.get("robots")
    robots = list(_default_robots(size))
    if robots_data is not None:
        if not isinstance(robots_data, dict):
            raise ConfigError("robots: expected a mapping robot name -> {x, y, yaw}")
        for name, item in robots_data.items():
            if not isinstance(name, str) or not ROBOT_NAME.fullmatch(name):
                raise ConfigError(f"robots: {str(name)[:40]!r} is not a robot name (lower-case "
                                  "letters, digits, _; e.g. uav, ugv1)")
            d = _check_keys(item, _START_KEYS, f"robots.{name}", required=("x", "y"))
            start = RobotStart(str(name), _num(d["x"], f"robots.{name}.x"),
                               _num(d["y"], f"robots.{name}.y"),
                               _check_yaw(_num(d.get("yaw", 0.0), f"robots.{name}.yaw"),
                                          f"robots.{name}.yaw"))
            robots = [r for r in robots if r.name != start.name] + [start]
    world = WorldSpec(size, tuple(boxes), tuple(marks), tuple(sorted(robots, key=lambda r: r.name)))
    check_world(world)
    return world


def check_world(world: WorldSpec) -> None:
    """Refuse a world whose stickers or starts lie outside the arena or under an obstacle."""
    half = world.half
    for mark in world.landmarks:
        if max(abs(mark.x), abs(mark.y)) + STICKER_SIZE / 2 > half:
            raise ConfigError(f"sticker {mark.number} at ({mark.x}, {mark.y}) is outside the arena")
        for box in world.obstacles:
            if box.distance(mark.x, mark.y) < STICKER_SIZE / 2:
                raise ConfigError(f"sticker {mark.number} lies under an obstacle")
    for robot in world.robots:
        if max(abs(robot.x), abs(robot.y)) >= half:
            raise ConfigError(f"robot {robot.name} starts outside the arena")
        for box in world.obstacles:
            if box.distance(robot.x, robot.y) < 0.4:
                raise ConfigError(f"robot {robot.name} starts inside an obstacle")


def load_world(path: str | Path) -> WorldSpec:
    """Load a world from a YAML (or JSON) file; ConfigError names the bad field."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ConfigError(f"cannot read world file {path}: {exc}") from exc
    except yaml.YAMLError as exc:
        raise ConfigError(f"world file {path} is not valid YAML: {exc}") from exc
    return from_dict(data)


def generate_world(seed: int, **options: Any) -> WorldSpec:
    """A solvable random world from ``seed`` (see ``multibot.sim.worldgen.generate``)."""
    from multibot.sim.worldgen import generate

    return generate(seed, **options)
