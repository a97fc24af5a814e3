"""The floor: memory independent of the arena, a periodic pattern on whole metres, stickers as
patches, the outside of the walls painted."""

import cv2
import numpy as np

from multibot.robots.camera import default_camera_info, project
from multibot.robots.interface import Pose
from multibot.sim.camera import render_downward
from multibot.sim.floor import OUTSIDE, TILE, floor_pyramid
from multibot.sim.world import Landmark, WorldSpec

INFO = default_camera_info()


def _bytes(world):
    return sum(level.image.nbytes + sum(p.image.nbytes for p in level.patches)
               for level in floor_pyramid(world))


def test_texture_memory_does_not_grow_with_the_arena():
    mark = (Landmark(3, 1.0, 1.0, 0.3),)
    small, large = _bytes(WorldSpec(20.0, (), mark)), _bytes(WorldSpec(200.0, (), mark))
    assert small == large < 30e6


def test_the_pattern_repeats_every_tile_and_lines_lie_on_whole_metres():
    world = WorldSpec(200.0, (), ())
    a = render_downward(world, Pose(3.3, -2.1, 4.0, yaw=0.4), INFO)
    b = render_downward(world, Pose(3.3 + 3 * TILE, -2.1 - 2 * TILE, 4.0, yaw=0.4), INFO)
    assert np.abs(a.astype(int) - b).max() <= 1
    pose = Pose(0.5, 0.5, 3.0)  # yaw 0: image up = +x, so the line x = 1 is an image row
    grey = cv2.cvtColor(render_downward(world, pose, INFO), cv2.COLOR_BGR2GRAY).astype(int)
    for x in (1.0, 1.5):
        (u, v), = project(np.array([[x, 0.5, 0.0]]), INFO, pose)[0]
        column = grey[:, int(round(u))]
        darkest = column[int(round(v)) - 1:int(round(v)) + 2].min()
        assert (darkest < np.median(column) - 10) == (x == 1.0)  # on the line, not between


def test_a_sticker_far_out_in_a_large_arena_is_drawn():
    mark = Landmark(6, 83.0, -71.5, 0.7)
    world = WorldSpec(180.0, (), (mark,))
    grey = cv2.cvtColor(render_downward(world, Pose(mark.x, mark.y, 4.0), INFO),
                        cv2.COLOR_BGR2GRAY)
    ys, xs = np.nonzero(grey > 230)  # the sticker's white paper, centred under the lens
    assert len(xs) > 1000 and abs(xs.mean() - INFO.cx) < 3 and abs(ys.mean() - INFO.cy) < 3


def test_beyond_the_walls_is_the_outside_colour():
    world = WorldSpec(20.0, (), ())
    pose = Pose(9.0, 0.0, 6.0)
    img = render_downward(world, pose, INFO)
    (u_in, v_in), (u_out, v_out) = project(np.array([[8.0, 0.0, 0.0], [11.5, 0.0, 0.0]]),
                                           INFO, pose)[0]
    assert tuple(img[int(v_out), int(u_out)]) == OUTSIDE
    assert tuple(img[int(v_in), int(u_in)]) != OUTSIDE


def test_a_sticker_across_the_front_cameras_plane_is_cut_not_lost(monkeypatch):
    """A sticker under the UGV's front camera, partly behind it: only the part in front is
    warped, into its bounding box, and the image equals warping the patch over the whole
    frame."""
    from multibot.robots.camera import front_camera_info
    from multibot.sim import floor
    from multibot.sim.camera import render

    info = front_camera_info()
    world = WorldSpec(20.0, (), (Landmark(8, 0.4, 0.1, 0.5),))
    pose = Pose(0.0, 0.0, 0.0, yaw=0.0)  # the lens 0.2 m ahead: the sticker spans its plane
    cut = render(world, pose, info)
    monkeypatch.setattr(floor, "_front_box", lambda corners: (0.0, info.width, 0.0, info.height))
    whole = render(world, pose, info)
    diff = np.abs(cut.astype(int) - whole)
    assert diff.max() <= 2 and (diff > 0).mean() < 0.01  # sub-pixel rounding of the two warps
    grey = cv2.cvtColor(cut, cv2.COLOR_BGR2GRAY)
    assert (grey[info.height // 2:] > 230).sum() > 500  # the sticker's paper is seen


def test_the_pyramid_cache_answers_each_world_with_its_own_stickers():
    a = WorldSpec(20.0, (), (Landmark(3, 1.0, 1.0, 0.3),))
    b = WorldSpec(20.0, (), (Landmark(5, -2.0, 4.0, 0.0),))
    first = floor_pyramid(a)
    assert floor_pyramid(a) is first
    assert floor_pyramid(WorldSpec(20.0, (), (Landmark(3, 1.0, 1.0, 0.3),))) is first  # equal
    other = floor_pyramid(b)
    assert other is not first
    assert np.allclose(other[0].corners[0, :, :2].mean(axis=0), (-2.0, 4.0))
    assert floor_pyramid(a) is first  # after another world, still its own
