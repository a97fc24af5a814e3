"""From an occupancy grid to a path in metres: obstacle inflation, then Theta*.

The robot is a disc of ``robot_radius``; every occupied cell (and everything outside the
geofence) is grown by it so the planner can treat the robot as a point. Planning first tries a
wider berth (``robot_radius + clearances[0]``) for safety and falls back to narrower ones where a
passage is narrow. Unknown cells count as free (optimistic planning); the path follower replans
when the map learns otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from multibot.robots.mapping.grid import GridGeometry
from multibot.robots.mapping.scan_match import distance_to
from multibot.robots.planning.theta_star import shortcut, theta_star

Point = tuple[float, float]


@dataclass(frozen=True)
class PlannerConfig:
    robot_radius: float = 0.42  # [m] disc that contains the robot (0.35), plus a margin
    clearances: tuple[float, ...] = (0.35, 0.12, 0.0)  # [m] extra berths, tried widest first
    goal_snap: float = 0.4  # [m] a goal this close to an inflated cell moves to free space
    start_escape: float = 1.0  # [m] a start inside the inflation may step out this far
    heuristic_weight: float = 1.5  # Theta* heuristic weight (speed), then string pulling


@dataclass(frozen=True)
class PlanResult:
    path: list[Point] | None  # [m] start ... goal, or None
    reason: str = ""  # why there is no path
    goal: Point | None = None  # the goal actually planned to (after snapping)


class Costmap:
    """Distance to the nearest obstacle for every cell, and the inflated grids derived from it."""

    def __init__(self, geometry: GridGeometry, obstacles: np.ndarray) -> None:
        self.geometry = geometry
        self.obstacles = obstacles
        if obstacles.any():
            self.distance = distance_to(obstacles) * geometry.resolution
        else:
            self.distance = np.full(obstacles.shape, np.inf)

    def blocked(self, radius: float) -> np.ndarray:
        """Cells whose centre is within ``radius`` [m] of an obstacle cell's centre."""
        return self.distance < radius + 1e-9

    def clearance_at(self, x: float, y: float) -> float:
        """Distance [m] from the cell of (x, y) to the nearest obstacle (0 outside the grid)."""
        r, c = self.geometry.to_cell(x, y)
        if not self.geometry.inside(r, c):
            return 0.0
        return float(self.distance[r, c])


def _nearest_free(blocked: np.ndarray, cell: tuple[int, int],
                  max_cells: int) -> tuple[int, int] | None:
    r0, c0 = cell
    ny, nx = blocked.shape
    lo_r, hi_r = max(0, r0 - max_cells), min(ny, r0 + max_cells + 1)
    lo_c, hi_c = max(0, c0 - max_cells), min(nx, c0 + max_cells + 1)
    free = np.argwhere(~blocked[lo_r:hi_r, lo_c:hi_c])
    if free.size == 0:
        return None
    free += (lo_r, lo_c)
    d = np.hypot(free[:, 0] - r0, free[:, 1] - c0)
    k = int(np.argmin(d))
    if d[k] > max_cells:
        return None
    return int(free[k, 0]), int(free[k, 1])


def _relax(blocked: np.ndarray, hard: np.ndarray, cell: tuple[int, int], cells: int) -> None:
    """Inside a disc of ``cells`` around ``cell`` only the robot's own radius blocks (``hard``):
    a wide berth everywhere else, yet start and goal may lie close to an obstacle."""
    r0, c0 = cell
    ny, nx = blocked.shape
    lo_r, hi_r = max(0, r0 - cells), min(ny, r0 + cells + 1)
    lo_c, hi_c = max(0, c0 - cells), min(nx, c0 + cells + 1)
    rr, cc = np.ogrid[lo_r:hi_r, lo_c:hi_c]
    disc = (rr - r0) ** 2 + (cc - c0) ** 2 <= cells * cells
    win = blocked[lo_r:hi_r, lo_c:hi_c]
    win[disc] = hard[lo_r:hi_r, lo_c:hi_c][disc]


def plan_path(costmap: Costmap, start: Point, goal: Point,
              config: PlannerConfig | None = None) -> PlanResult:
    """A collision-free any-angle path from ``start`` to ``goal`` [m] for a disc robot."""
    cfg = config or PlannerConfig()
    geo = costmap.geometry
    gcell = geo.to_cell(*goal)
    scell = geo.to_cell(*start)
    if not geo.inside(*gcell):
        return PlanResult(None, f"goal ({goal[0]:.2f}, {goal[1]:.2f}) is outside the map")
    if not geo.inside(*scell):
        return PlanResult(None, f"start ({start[0]:.2f}, {start[1]:.2f}) is outside the map")
    if costmap.obstacles[gcell]:
        return PlanResult(None, f"goal ({goal[0]:.2f}, {goal[1]:.2f}) is inside an obstacle")
    res = geo.resolution
    hard = costmap.blocked(cfg.robot_radius)
    g_used = gcell
    if hard[gcell]:  # closer to an obstacle than the robot's radius: the nearest spot it fits
        snap = _nearest_free(hard, gcell, int(math.ceil(cfg.goal_snap / res)))
        if snap is None:
            return PlanResult(None, f"goal ({goal[0]:.2f}, {goal[1]:.2f}) is too close to an "
                              f"obstacle for the robot ({cfg.robot_radius:.2f} m radius)")
        g_used = snap
    s_used = scell
    if hard[scell]:
        esc = _nearest_free(hard, scell, int(math.ceil(cfg.start_escape / res)))
        if esc is None:
            return PlanResult(None, "the robot is boxed in by obstacles")
        s_used = esc
    last_reason = ""
    for radius in (cfg.robot_radius + c for c in cfg.clearances):
        blocked = costmap.blocked(radius)
        if radius > cfg.robot_radius:
            relax = int(math.ceil((radius + res) / res))
            _relax(blocked, hard, g_used, relax)
            _relax(blocked, hard, s_used, relax)
        cells = theta_star(blocked, s_used, g_used, cfg.heuristic_weight)
        if cells is None:
            last_reason = f"no collision-free path to ({goal[0]:.2f}, {goal[1]:.2f})"
            continue
        cells = shortcut(blocked, cells)
        pts = [geo.center(r, c) for r, c in cells]
        gx, gy = (goal if g_used == gcell else pts[-1])
        inner = pts[1:-1] if s_used == scell else pts[:-1]  # keep an escape cell
        path = [start, *inner, (gx, gy)]
        if len(cells) == 1:
            path = [start, (gx, gy)]
        return PlanResult(_dedupe(path), "", (gx, gy))
    return PlanResult(None, last_reason)


def _dedupe(path: list[Point]) -> list[Point]:
    out = [path[0]]
    for p in path[1:]:
        if math.dist(p, out[-1]) > 1e-6:
            out.append(p)
    if len(out) == 1:
        out.append(path[-1])
    return out
