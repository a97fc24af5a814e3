"""The grey renderer against the renderer before it, grey and colour readers of a frame, and
determinism of the simulator's grey frames.

``data/ref_*.png`` are BGR frames (noise-free) of the renderer at commit c9d85e3, before frames
were rendered in grey: world ``generate_world(0)``, poses 20 and 55 of ``bench.sim``'s flight
(downward camera), 33 and 6 of its drive (front camera), and pose 55 with a UGV 1 m ahead,
0.5 m right of the UAV's position (``_cases`` below rebuilds them)."""

from pathlib import Path

import cv2
import numpy as np
import pytest

from multibot.bench.sim import _flight_poses, _ground_poses
from multibot.robots.interface import CameraImage, Pose
from multibot.sim.camera import LUMA_NOISE, add_grey_noise, luma, render, render_grey
from multibot.sim.config import UGV_BODY, UGV_COLOUR, SimConfig
from multibot.sim.drivers import sim_team
from multibot.sim.simulator import Simulator
from multibot.sim.world import Box
from multibot.sim.worldgen import generate_world

DATA = Path(__file__).parent / "data"
WORLD = generate_world(0)
CFG = SimConfig()


def _cases():
    flight, drive = _flight_poses(120, WORLD.half), _ground_poses(120, WORLD.half)
    p = flight[55]
    ugv = (Box(p.x + 1.0, p.y - 0.5, UGV_BODY[0], UGV_BODY[1], 0.4, UGV_BODY[2]), UGV_COLOUR)
    return {"down20": (flight[20], CFG.camera_info, []), "down55": (p, CFG.camera_info, []),
            "front33": (drive[33], CFG.front_info, []), "front6": (drive[6], CFG.front_info, []),
            "down55_ugv": (p, CFG.camera_info, [ugv])}


@pytest.mark.parametrize("name", sorted(_cases()))
def test_the_grey_frame_is_the_luma_of_the_previous_renderer(name):
    pose, info, extra = _cases()[name]
    before = cv2.imread(str(DATA / f"ref_{name}.png"))
    frame = render_grey(WORLD, pose, info, extra_boxes=extra)
    diff = np.abs(frame.grey.astype(int) - cv2.cvtColor(before, cv2.COLOR_BGR2GRAY))
    # the same picture; faces and the floor beyond the walls are now filled without
    # anti-aliasing, so only pixels on their edges differ by more than rounding
    assert diff.mean() < 0.5
    assert (diff > 2).mean() < 0.015
    colour = np.abs(frame.colour().astype(int) - before).max(axis=2)
    assert colour.mean() < 0.2 and (colour > 2).mean() < 0.01


def test_colour_paints_the_boxes_and_the_outside_over_the_grey_frame():
    pose, info, extra = _cases()["down55_ugv"]
    frame = render_grey(WORLD, pose, info, extra_boxes=extra)
    bgr = frame.colour()
    b, g, r = (bgr[..., i].astype(int) for i in range(3))
    green = (g > b + 60) & (g > r + 60)
    assert green.sum() > 1000  # the UGV is there in colour
    # the grey frame holds the luma of the colour frame there (all but its painted edges)
    own = cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY)
    assert (np.abs(frame.grey[green].astype(int) - own[green]) <= 1).mean() > 0.9
    painted = np.zeros_like(frame.grey)
    for pts, _ in frame.paints:
        cv2.fillConvexPoly(painted, pts, 255, cv2.LINE_8, 4)
    floor = cv2.dilate(painted, np.ones((5, 5), np.uint8)) == 0  # AA edges reach 2 px
    assert floor.mean() > 0.5
    assert (bgr[floor] == frame.grey[floor][:, None]).all()  # elsewhere: the grey frame


def test_grey_noise_is_what_the_detector_saw_of_colour_noise():
    flat = np.full((480, 640), 128, np.uint8)
    grey = add_grey_noise(flat, 2.0, np.random.default_rng(3)).astype(float)
    colour = cv2.cvtColor(render_noise_bgr(2.0), cv2.COLOR_BGR2GRAY).astype(float)
    assert abs(grey.std() - colour.std()) < 0.1
    assert abs(grey.std() - 2.0 * LUMA_NOISE) < 0.1


def render_noise_bgr(sigma):
    from multibot.sim.camera import add_noise

    return add_noise(np.full((480, 640, 3), 128, np.uint8), sigma, np.random.default_rng(4))


def test_luma_is_opencvs():
    colours = np.random.default_rng(6).integers(0, 256, (500, 3)).astype(np.uint8)
    ours = [luma(tuple(int(v) for v in c)) for c in colours]
    theirs = cv2.cvtColor(colours[None], cv2.COLOR_BGR2GRAY)[0].tolist()
    assert ours == theirs and luma((255, 255, 255)) == 255


def test_render_is_the_grey_frame_in_colour_and_draws_as_many_integers():
    pose, info, _ = _cases()["down20"]
    a, b = np.random.default_rng(5), np.random.default_rng(5)
    bgr = render(WORLD, pose, info, noise=2.0, rng=a)
    grey = render_grey(WORLD, pose, info, noise=2.0, rng=b).grey
    assert a.integers(1 << 30) == b.integers(1 << 30)  # the same stream after one frame each
    assert np.abs(cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY).astype(int) - grey).mean() < 2.5


def test_a_grey_frame_computes_colour_only_when_read_and_keeps_it():
    grey = np.arange(12, dtype=np.uint8).reshape(3, 4)
    grey.setflags(write=False)
    calls = []

    def colour(g):
        calls.append(1)
        return cv2.cvtColor(g, cv2.COLOR_GRAY2BGR)

    frame = CameraImage.from_grey(1.0, grey, CFG.camera_info, Pose(0, 0, 1), colour)
    assert frame.grey is grey and not calls
    assert frame.image.shape == (3, 4, 3) and frame.image is frame.image and len(calls) == 1
    assert not frame.image.flags.writeable
    with pytest.raises(AttributeError):
        frame.stamp = 2.0


def test_a_colour_frame_gives_its_luma():
    bgr = np.zeros((2, 2, 3), np.uint8)
    bgr[..., 1] = 200
    frame = CameraImage(0.5, bgr, CFG.camera_info, Pose(0, 0, 1))
    assert frame.image is bgr
    assert (frame.grey == luma((0, 200, 0))).all() and frame.grey.flags.writeable


def _frames(seed):
    sim = Simulator.from_seed(seed)
    team = sim_team(sim)
    team.uav.arm()
    team.uav.takeoff(4.0)
    team.ugv.cmd_vel(0.5, 0.3)
    out = []
    for _ in range(4):
        team.clock.sleep(0.5)
        frame = team.uav.camera()
        out.append((frame.stamp, frame.grey.tobytes(), team.ugv.camera().grey.tobytes()))
    return out


def test_the_simulators_grey_frames_are_a_function_of_the_seed():
    a, b = _frames(2), _frames(2)
    assert a == b
    assert a != _frames(3)
    assert len({f[1] for f in a}) == 4  # fresh noise (and a moving view) every frame


def test_a_box_may_be_seen_only_near_the_view():
    from multibot.sim.camera import box_may_be_seen

    down = Pose(0.0, 0.0, 5.0)  # footprint +-5 m across, +-3.75 m along the body x axis
    ugv = (UGV_BODY[0], UGV_BODY[1], 0.0, UGV_BODY[2])
    assert box_may_be_seen(Box(1.0, 2.0, *ugv), down, CFG.camera_info)
    assert box_may_be_seen(Box(0.0, 5.2, *ugv), down, CFG.camera_info)  # its edge reaches in
    assert not box_may_be_seen(Box(0.0, 7.0, *ugv), down, CFG.camera_info)
    assert not box_may_be_seen(Box(-9.0, 0.0, *ugv), down, CFG.camera_info)
    front = Pose(0.0, 0.0, 0.0, yaw=0.0)  # the UGV's front camera looks along +x
    assert box_may_be_seen(Box(4.0, 0.5, *ugv), front, CFG.front_info)
    assert not box_may_be_seen(Box(-4.0, 0.0, *ugv), front, CFG.front_info)
