"""Generated worlds of any allowed size: box density, bounds, reachability at 40 m."""

import numpy as np
import pytest

from multibot.domain.errors import ConfigError
from multibot.sim.worldgen import check_boxes, default_boxes, free_grid, generate_world, reachable


def test_box_count_scales_with_the_floor_area():
    assert default_boxes(20.0) == (6, 10)
    assert default_boxes(40.0) == (24, 40)
    for seed in range(3):
        world = generate_world(seed, size=40.0)
        assert world.size == 40.0 and 24 <= len(world.obstacles) <= 40
        assert all(reachable(world, [(m.x, m.y) for m in world.landmarks], radius=0.6))
        assert max(abs(v) for r in world.robots for v in (r.x, r.y)) > 15.0  # a far corner


def test_explicit_box_counts_and_their_bounds():
    world = generate_world(1, size=30.0, obstacles=(2, 2))
    assert len(world.obstacles) == 2
    with pytest.raises(ConfigError, match="at most 40 fit a 20 m arena"):
        check_boxes((0, 41), 20.0)
    with pytest.raises(ConfigError, match="MIN <= MAX"):
        generate_world(1, obstacles=(5, 3))
    with pytest.raises(ConfigError, match="outside 4-200 m"):
        generate_world(1, size=1000.0)


def test_free_grid_windows_match_the_whole_grid_test():
    """Each box is tested only on the cells near it: the same grid as testing every cell."""
    world = generate_world(5, size=24.0)
    free = free_grid(world, 0.35)
    n = free.shape[0]
    c = -world.half + (np.arange(n) + 0.5) * 0.1
    xx, yy = np.meshgrid(c, c)
    full = (np.abs(xx) < world.half - 0.35) & (np.abs(yy) < world.half - 0.35)
    for box in world.obstacles:
        full &= box.distance(xx, yy) > 0.35
    assert (free == full).all()
