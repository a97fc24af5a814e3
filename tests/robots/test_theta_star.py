"""Lazy Theta* and the metric planner: paths never cross an inflated obstacle; known lengths."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from multibot.robots.mapping.grid import GridGeometry
from multibot.robots.planning.costmap import Costmap, PlannerConfig, plan_path
from multibot.robots.planning.theta_star import (
    line_of_sight,
    path_length,
    shortcut,
    supercover,
    theta_star,
)


def cells_length(cells):
    return path_length([(float(r), float(c)) for r, c in cells])


def test_empty_grid_gives_the_straight_line():
    blocked = np.zeros((60, 60), bool)
    cells = theta_star(blocked, (5, 5), (35, 45))
    assert cells == [(5, 5), (35, 45)]
    assert cells_length(cells) == 50.0


def test_wall_with_a_gap_gives_the_length_around_its_end():
    blocked = np.zeros((50, 50), bool)
    blocked[0:40, 25] = True  # a wall, open above row 39
    cells = theta_star(blocked, (10, 10), (10, 40))
    assert cells is not None
    # the shortest path bends around the wall's end cell, whose top corners are (39.5, 24.5/25.5)
    lower = math.dist((10, 10), (39.5, 24.5)) + 1 + math.dist((39.5, 25.5), (10, 40))
    length = cells_length(cells)
    assert lower <= length <= lower * 1.03
    assert all(r >= 40 for r, _ in cells[1:-1])


def test_diagonal_through_a_blocked_corner_has_no_line_of_sight():
    blocked = np.zeros((3, 3), bool)
    blocked[0, 1] = True
    flat = blocked.ravel().tolist()
    assert not line_of_sight(flat, 3, (0, 0), (1, 1))
    assert line_of_sight(flat, 3, (1, 0), (2, 1))


def test_no_path_when_the_goal_is_walled_off():
    blocked = np.zeros((20, 20), bool)
    blocked[8:13, 8] = blocked[8:13, 12] = blocked[8, 8:13] = blocked[12, 8:13] = True
    assert theta_star(blocked, (2, 2), (10, 10)) is None


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), density=st.floats(0.05, 0.3))
def test_paths_never_cross_a_blocked_cell(seed, density):
    rng = np.random.default_rng(seed)
    blocked = rng.random((30, 30)) < density
    start, goal = (0, 0), (29, 29)
    blocked[start] = blocked[goal] = False
    cells = theta_star(blocked, start, goal, weight=float(rng.choice([1.0, 1.5])))
    if cells is None:  # no path only when no 8-connected route without corner cutting exists
        assert not _has_path_no_corner_cut(~blocked, start, goal)
        return
    assert cells[0] == start and cells[-1] == goal
    for path in (cells, shortcut(blocked, cells)):
        for a, b in zip(path, path[1:], strict=False):
            assert not any(blocked[c] for c in supercover(a, b))
    assert cells_length(shortcut(blocked, cells)) <= cells_length(cells) + 1e-9


def _has_path_no_corner_cut(free, start, goal):
    from collections import deque

    ny, nx = free.shape
    seen, todo = {start}, deque([start])
    while todo:
        r, c = todo.popleft()
        if (r, c) == goal:
            return True
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                v = (r + dr, c + dc)
                if (dr or dc) and 0 <= v[0] < ny and 0 <= v[1] < nx and free[v] and v not in seen:
                    if dr and dc and not (free[r + dr, c] and free[r, c + dc]):
                        continue
                    seen.add(v)
                    todo.append(v)
    return False


def _box_world():
    geo = GridGeometry.square(5.0, 0.1)
    obs = np.zeros(geo.shape, bool)
    obs[40:60, 30:70] = True  # a 4 m x 2 m box in the middle (x -2..2, y -1..1)
    return geo, Costmap(geo, obs)


def test_metric_path_keeps_the_robot_radius_from_obstacles():
    geo, cm = _box_world()
    cfg = PlannerConfig(robot_radius=0.4, clearances=(0.2, 0.0))
    result = plan_path(cm, (0.0, -3.0), (0.0, 3.0), cfg)
    assert result.path is not None
    pts = np.array(result.path)
    for a, b in zip(pts, pts[1:], strict=False):
        for t in np.linspace(0, 1, 50):
            x, y = a + t * (b - a)
            if math.dist((x, y), (0.0, -3.0)) > 0.1 and math.dist((x, y), (0.0, 3.0)) > 0.1:
                assert cm.clearance_at(x, y) >= 0.4 - 1e-6
    # around the box's short side: at least the detour past a corner at (+-2.4, +-1.4)
    lower = 2 * math.dist((0, -3), (2.0, -1.0)) + 2.0
    assert path_length(result.path) > lower


def test_goal_inside_an_obstacle_is_refused_with_a_reason():
    _, cm = _box_world()
    result = plan_path(cm, (0.0, -3.0), (0.5, 0.0))
    assert result.path is None
    assert "inside an obstacle" in result.reason
