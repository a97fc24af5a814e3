"""Seeded world generation: always solvable arenas (rejection sampling + grid flood fill).

The same seed gives the same world, byte for byte (one ``numpy.random.Generator`` seeded from
it, values rounded to millimetres and milliradians). A generated world is solvable:

* the start poses are free, with a clear disc around them;
* every sticker lies on the open floor, not under or inside a box, not overlapping another
  sticker, at least ``wall_margin`` from the walls;
* every sticker is reachable by the UGV: its centre lies in the connected component of the UGV
  start on the free grid, where the grid is the floor minus boxes and walls inflated by
  ``PLAN_RADIUS`` (the footprint radius plus a planner's safety margin; a 4-connected flood
  fill, ``scipy.ndimage.label``).

Any arena size the site allows (``multibot.domain.site``); the number of boxes scales with the
floor area unless given: ``DEFAULT_BOXES`` per 20 m x 20 m (``default_boxes``).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from multibot.domain.errors import ConfigError
from multibot.domain.fleet import DEFAULT_FLEET, fleet_names, robot_type
from multibot.domain.landmarks import DIGITS, STICKER_SIZE
from multibot.domain.site import check_size
from multibot.sim.world import DEFAULT_ARENA, Box, Landmark, RobotStart, WorldSpec

UGV_RADIUS = 0.35  # [m] the UGV's footprint radius
PLAN_RADIUS = 0.6  # [m] generated worlds: stickers reachable with this much clearance, so a
#                    planner that inflates obstacles by a safety margin still finds a way
GRID = 0.1  # [m] cell size of the reachability grid
START_CLEARANCE = 1.6  # [m] no box within this distance of a start pose
STICKER_GAP = 0.5  # [m] free floor between two stickers
BOX_STICKER_GAP = 0.3  # [m] free floor between a sticker and a box
DEFAULT_BOXES = (6, 10)  # (min, max) boxes in a 20 m x 20 m arena: the default density
MAX_BOX_DENSITY = 0.1  # [1/m^2] more boxes than this per square metre of floor are refused


def default_boxes(size: float) -> tuple[int, int]:
    """(min, max) box count of an arena of side ``size`` [m] at the default density."""
    scale = (size / DEFAULT_ARENA) ** 2
    return (int(round(DEFAULT_BOXES[0] * scale)), int(round(DEFAULT_BOXES[1] * scale)))


def check_boxes(boxes: tuple[int, int], size: float) -> tuple[int, int]:
    """A (min, max) box count an arena of side ``size`` [m] can hold, else ConfigError."""
    lo, hi = boxes
    cap = int(MAX_BOX_DENSITY * size * size)
    if not 0 <= lo <= hi:
        raise ConfigError(f"boxes: {lo},{hi} must be 0 <= MIN <= MAX")
    if hi > cap:
        raise ConfigError(f"boxes: at most {cap} fit a {size:g} m arena "
                          f"({MAX_BOX_DENSITY:g} per square metre), got {hi}")
    return lo, hi


def _r(value: float, digits: int = 3) -> float:
    return float(round(float(value), digits))


FLEET_SPACING = 1.2  # [m] between the starts of neighbouring UGVs of a fleet
PAD_SPACING = 3.0  # [m] between neighbouring UAV pads of a fleet (the UAVs' separation zone)


def _starts(rng: np.random.Generator, half: float,
            fleet: dict[str, int] | None = None) -> tuple[RobotStart, ...]:
    """UGV and UAV pad in a random corner, facing the centre; a fleet's further UGVs and UAV
    pads in two rows from there along the wall."""
    sx, sy = rng.choice([-1.0, 1.0], size=2)
    off = min(2.0, half * 0.3)
    ux, uy = sx * (half - off), sy * (half - off)
    yaw = _r(math.atan2(-sy, -sx), 4)
    counts = fleet or DEFAULT_FLEET
    names = fleet_names(counts)
    uavs = [n for n in names if robot_type(n) == "uav"]
    ugvs = [n for n in names if robot_type(n) == "ugv"]
    # UAV pads farther apart (``PAD_SPACING``, less on a small site): out of each other's
    # separation zone from the start
    pad = min(PAD_SPACING, 2 * (half - off) / max(1, len(uavs) - 1))
    out = [RobotStart(n, _r(ux - sx * pad * k), _r(uy - sy * 1.2), yaw)
           for k, n in enumerate(uavs)]
    out += [RobotStart(n, _r(ux - sx * FLEET_SPACING * k), _r(uy), yaw)
            for k, n in enumerate(ugvs)]
    return tuple(out)


def free_grid(world: WorldSpec, radius: float = UGV_RADIUS, cell: float = GRID) -> np.ndarray:
    """Boolean grid [row=y index from south, col=x index from west]: True where a disc of
    ``radius`` fits without touching a box or a wall."""
    n = int(round(world.size / cell))
    centres = -world.half + (np.arange(n) + 0.5) * cell
    xx, yy = np.meshgrid(centres, centres)
    free = (np.abs(xx) < world.half - radius) & (np.abs(yy) < world.half - radius)
    for box in world.obstacles:  # only the window of cells near each box
        reach = box.radius + radius + cell
        j0, j1 = np.searchsorted(centres, (box.x - reach, box.x + reach), side="right")
        i0, i1 = np.searchsorted(centres, (box.y - reach, box.y + reach), side="right")
        win_x, win_y = xx[i0:i1, j0:j1], yy[i0:i1, j0:j1]
        near = (np.abs(win_x - box.x) < reach) & (np.abs(win_y - box.y) < reach)
        if near.any():
            free[i0:i1, j0:j1][near] &= box.distance(win_x[near], win_y[near]) > radius
    return free


def reachable(world: WorldSpec, points: list[tuple[float, float]],
              radius: float = UGV_RADIUS) -> list[bool]:
    """Whether the UGV (a disc of ``radius``) can drive from its start to each point."""
    free = free_grid(world, radius)
    labels, _ = ndimage.label(free)
    n = free.shape[0]

    def cell(x: float, y: float) -> tuple[int, int]:
        i = min(n - 1, max(0, int((y + world.half) / GRID)))
        j = min(n - 1, max(0, int((x + world.half) / GRID)))
        return i, j

    start = next(r for r in world.robots if robot_type(r.name) == "ugv")
    home = labels[cell(start.x, start.y)]
    if home == 0:
        return [False] * len(points)
    return [bool(labels[cell(x, y)] == home) for x, y in points]


def _place_boxes(rng: np.random.Generator, half: float, starts: tuple[RobotStart, ...],
                 count: int) -> list[Box]:
    boxes: list[Box] = []
    tries = 0
    while len(boxes) < count and tries < max(500, 50 * count):
        tries += 1
        w, h = rng.uniform(0.8, 3.2), rng.uniform(0.8, 2.4)
        lim = half - 1.5
        box = Box(_r(rng.uniform(-lim, lim)), _r(rng.uniform(-lim, lim)), _r(w), _r(h),
                  _r(rng.uniform(-math.pi, math.pi), 4), _r(rng.uniform(0.5, 1.5), 2))
        if any(box.distance(s.x, s.y) < START_CLEARANCE for s in starts):
            continue
        if any(math.hypot(box.x - o.x, box.y - o.y) < 0.5 * (box.radius + o.radius) + 0.8
               for o in boxes):
            continue
        boxes.append(box)
    return boxes


def _place_stickers(rng: np.random.Generator, world: WorldSpec,
                    wall_margin: float) -> list[Landmark] | None:
    half = world.half
    reach_r = STICKER_SIZE * math.sqrt(0.5)  # circumscribed radius of a sticker
    lim = half - wall_margin - reach_r
    marks: list[Landmark] = []
    for number in DIGITS:
        for _ in range(300):
            x, y = _r(rng.uniform(-lim, lim)), _r(rng.uniform(-lim, lim))
            yaw = _r(rng.uniform(-math.pi, math.pi), 4)
            if any(b.distance(x, y) < reach_r + BOX_STICKER_GAP for b in world.obstacles):
                continue
            if any(math.hypot(x - m.x, y - m.y) < 2 * reach_r + STICKER_GAP for m in marks):
                continue
            if any(math.hypot(x - s.x, y - s.y) < 1.2 for s in world.robots):
                continue
            marks.append(Landmark(number, x, y, yaw))
            break
        else:
            return None
    return marks


def generate_world(seed: int, *, size: float = DEFAULT_ARENA,
                   obstacles: tuple[int, int] | None = None,
                   wall_margin: float = 0.5, fleet: dict[str, int] | None = None) -> WorldSpec:
    """A solvable random world from ``seed``: ``obstacles`` = (min, max) box count (default:
    ``default_boxes(size)``); ``fleet``: robots per type (default one UAV and one UGV, the
    same world as ever). A size or count outside the bounds is a ConfigError."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    size = check_size(size)
    obstacles = check_boxes(obstacles if obstacles is not None else default_boxes(size), size)
    rng = np.random.default_rng(int(seed))
    half = size / 2
    for _ in range(50):
        starts = _starts(rng, half, fleet)
        count = int(rng.integers(obstacles[0], obstacles[1] + 1))
        boxes = _place_boxes(rng, half, starts, count)
        base = WorldSpec(size, tuple(boxes), (), starts, int(seed))
        marks = _place_stickers(rng, base, wall_margin)
        if marks is None:
            continue
        if not all(reachable(base, [(m.x, m.y) for m in marks], PLAN_RADIUS)):
            continue
        return WorldSpec(size, tuple(boxes), tuple(marks), starts, int(seed))
    raise RuntimeError(f"no solvable world found for seed {seed} after 50 tries")
