"""Top-down drawing: things are drawn where the arena frame says (x east, y north)."""

import numpy as np

from multibot.robots.interface import Pose
from multibot.sim.render import TopView, render_map
from multibot.sim.world import Box, RobotStart, WorldSpec


def test_boxes_and_robots_are_drawn_at_their_places():
    world = WorldSpec(10.0, (Box(3.0, 2.0, 1.0, 1.0, 0.0, 1.0),), (),
                      (RobotStart("uav", 0.0, -3.0), RobotStart("ugv", -3.0, 3.0)))
    img = render_map(world, px_per_m=20)
    view = TopView(world, 20)
    u, v = view.px(3.3, 2.3)  # off the height label
    assert tuple(img[v, u]) == (70, 120, 185)  # box fill, north-east quadrant
    u, v = view.px(-3.0, 3.0)
    b, g, r = (int(c) for c in img[v, u])
    assert g > b + 60 and g > r + 60  # the UGV, north-west
    assert img.shape == (view.size, view.size, 3)


def test_poses_and_trails_override_the_starts():
    world = WorldSpec(10.0, (), ())
    img = render_map(world, px_per_m=20, poses={"ugv": Pose(2.0, -2.0)},
                     trails={"ugv": [(-4.0, -4.0), (2.0, -2.0)]})
    view = TopView(world, 20)
    u, v = view.px(2.0, -2.0)
    assert img[v, u, 1] > img[v, u, 0] + 60
    u, v = view.px(-1.0, -3.0)  # on the trail
    assert np.any(img[v - 1:v + 2, u - 1:u + 2, 1].astype(int) >
                  img[v - 1:v + 2, u - 1:u + 2, 0].astype(int) + 40)
