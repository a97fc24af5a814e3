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

import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from multibot.domain.errors import ConfigError
from multibot.domain.fleet import MAX_PER_TYPE, check_robot_name, robot_type
from multibot.domain.landmarks import DIGITS, STICKER_SIZE
from multibot.domain.site import SIZE_MAX, SIZE_MIN, Site
from multibot.domain.yamlfile import read_yaml, validate

MIN_START_GAP = 0.8  # [m] between two robots' starts (a UGV is a 0.35 m disc)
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
class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


class _ArenaFile(_Strict):
    size: float = DEFAULT_ARENA  # [m] a side, within the site's bounds (multibot.domain.site)

    @field_validator("size")
    @classmethod
    def _bounded(cls, size: float) -> float:
        if not SIZE_MIN <= size <= SIZE_MAX:
            raise ValueError(f"{size:g} m is outside {SIZE_MIN:g}-{SIZE_MAX:g} m "
                             "(a side of the square arena)")
        return size


class _BoxFile(_Strict):
    x: float
    y: float
    w: float = Field(gt=0)
    h: float = Field(gt=0)
    yaw: float = Field(0.0, ge=-YAW_MAX, le=YAW_MAX)
    height: float = Field(DEFAULT_BOX_HEIGHT, gt=0, le=BOX_HEIGHT_MAX)


class _LandmarkFile(_Strict):
    number: int = Field(ge=DIGITS[0], le=DIGITS[-1])
    x: float
    y: float
    yaw: float = Field(0.0, ge=-YAW_MAX, le=YAW_MAX)


class _StartFile(_Strict):
    x: float
    y: float
    yaw: float = Field(0.0, ge=-YAW_MAX, le=YAW_MAX)


class WorldFile(_Strict):
    """The world file format (YAML or JSON): what ``to_dict`` writes."""

    arena: _ArenaFile = _ArenaFile()
    obstacles: list[_BoxFile] | None = Field(None, max_length=BOXES_MAX)
    landmarks: list[_LandmarkFile] | None = None
    robots: dict[str, _StartFile] | None = None

    @model_validator(mode="after")
    def _one_sticker_per_digit(self) -> WorldFile:
        numbers = [m.number for m in self.landmarks or ()]
        twice = sorted({n for n in numbers if numbers.count(n) > 1})
        if twice:
            raise ValueError(f"sticker {twice[0]} appears twice")
        return self

    @model_validator(mode="after")
    def _boxes_and_names_in_range(self) -> WorldFile:
        size = self.arena.size
        for i, b in enumerate(self.obstacles or ()):
            if max(abs(b.x), abs(b.y)) > size / 2:
                raise ValueError(f"obstacles.{i}: centre ({b.x:g}, {b.y:g}) is outside the arena")
            if max(b.w, b.h) > 2 * size:
                raise ValueError(f"obstacles.{i}: {b.w:g} x {b.h:g} m is larger than the arena "
                                 f"allows (sides <= {2 * size:g} m)")
        for name in self.robots or {}:
            if not ROBOT_NAME.fullmatch(name):
                raise ValueError(f"robots: {name[:40]!r} is not a robot name (lower-case "
                                 "letters, digits, _; e.g. uav, ugv1)")
        return self

    def spec(self) -> WorldSpec:
        """The world; a type of robot the file does not name gets its default start."""
        size = self.arena.size
        named = self.robots or {}
        for name in named:
            check_robot_name(name, f"robots.{name}")
        kinds = {robot_type(n) for n in named}
        robots = {r.name: r for r in _default_robots(size) if robot_type(r.name) not in kinds}
        for name, start in named.items():
            robots[name] = RobotStart(name, start.x, start.y, start.yaw)
        for kind in kinds:
            mine = [n for n in named if robot_type(n) == kind]
            if len(mine) > 1 and kind in mine:
                raise ConfigError(f"robots: {kind!r} with {', '.join(sorted(mine))}: name a "
                                  f"fleet's robots {kind}1, {kind}2, ... (one alone: {kind})")
            if len(mine) > MAX_PER_TYPE:
                raise ConfigError(f"robots: {len(mine)} of type {kind}, at most {MAX_PER_TYPE}")
        return WorldSpec(
            size,
            tuple(Box(b.x, b.y, b.w, b.h, b.yaw, b.height) for b in self.obstacles or ()),
            tuple(Landmark(m.number, m.x, m.y, m.yaw) for m in self.landmarks or ()),
            tuple(sorted(robots.values(), key=lambda r: r.name)))


def from_dict(data: Any, source: str = "world") -> WorldSpec:
    """Build and check a world from its dict form; ``ConfigError`` names the bad field."""
    world = validate(WorldFile, data, source, "world").spec()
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
    for i, robot in enumerate(world.robots):
        if max(abs(robot.x), abs(robot.y)) >= half:
            raise ConfigError(f"robot {robot.name} starts outside the arena")
        for other in world.robots[i + 1:]:
            if math.hypot(robot.x - other.x, robot.y - other.y) < MIN_START_GAP:
                raise ConfigError(f"robots {robot.name} and {other.name} start closer than "
                                  f"{MIN_START_GAP:g} m")
        for box in world.obstacles:
            if box.distance(robot.x, robot.y) < 0.4:
                raise ConfigError(f"robot {robot.name} starts inside an obstacle")


def load_world(path: str | Path) -> WorldSpec:
    """Load a world from a YAML (or JSON) file; ConfigError names the bad field."""
    return from_dict(read_yaml(path, "world file"), str(path))
