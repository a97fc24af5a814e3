"""The digit detector on frames rendered by the simulator's downward camera."""

import math

import numpy as np
import pytest

from multibot.robots.camera import default_camera_info
from multibot.robots.interface import Pose
from multibot.robots.perception import DigitDetector, pixel_to_floor
from multibot.sim.camera import render_downward
from multibot.sim.drivers import sim_team
from multibot.sim.world import Box, Landmark, WorldSpec
from multibot.sim.worldgen import generate_world
from multibot.training.frames import visible_stickers

INFO = default_camera_info()


@pytest.fixture(scope="module")
def detector():
    return DigitDetector()


@pytest.fixture(scope="module")
def world():
    return generate_world(4242)


def _views(mark, altitude, yaw, rng):
    """A pose that sees ``mark`` off-centre, small tilt."""
    off = rng.uniform(-0.35, 0.35, 2) * altitude
    roll, pitch = rng.normal(0, 0.04, 2)
    return Pose(mark.x + off[0], mark.y + off[1], altitude, float(roll), float(pitch), yaw)


def test_finds_each_digit_at_several_rotations_and_altitudes(detector, world):
    rng = np.random.default_rng(11)
    seen = {n: 0 for n in range(1, 10)}
    shown = 0
    for mark in world.landmarks:
        for altitude in (2.5, 5.0, 8.5):
            for yaw in (0.3, 2.1, -1.9):  # the sticker's rotation in the image changes with yaw
                pose = _views(mark, altitude, yaw, rng)
                vis = [v for v in visible_stickers(world, INFO, pose) if v.mark == mark]
                if not vis or not vis[0].full:
                    continue
                shown += 1
                dets = detector.detect(render_downward(world, pose, INFO))
                assert all(any(v.mark.number == d.number and
                               math.hypot(d.u - v.u, d.v - v.v) < 0.3 * v.size_px
                               for v in visible_stickers(world, INFO, pose)) for d in dets), \
                    f"a wrong detection seen from {pose}: {dets}"
                seen[mark.number] += any(d.number == mark.number for d in dets)
    assert shown >= 70
    assert all(count >= 7 for count in seen.values()), seen
    assert sum(seen.values()) >= shown - 2


@pytest.mark.parametrize("altitude", [3.0, 6.0, 9.0])
def test_six_and_nine_half_a_turn_apart_are_told_apart(detector, altitude):
    # a 9 turned by 180 deg looks like a 6 but for the underline bar
    world = WorldSpec(landmarks=(Landmark(6, -1.2, 0.0, 0.0), Landmark(9, 1.2, 0.0, math.pi),
                                 Landmark(5, 0.0, 1.5, 0.0)))
    for yaw in np.linspace(-math.pi, math.pi, 6, endpoint=False):
        pose = Pose(0.0, 0.0, altitude, 0.0, 0.0, float(yaw))
        dets = detector.detect(render_downward(world, pose, INFO))
        where = {d.number: pixel_to_floor(d.u, d.v, INFO, pose) for d in dets}
        assert set(where) == {5, 6, 9}, (yaw, dets)
        assert where[6][0] < -0.9 and where[9][0] > 0.9


def test_empty_floor_and_box_tops_give_no_detection(detector):
    world = WorldSpec(obstacles=(Box(1.0, 1.0, 0.9, 0.9, 0.3, 1.0), Box(-2.0, 0.5, 3.0, 0.8, 1.0),
                                 Box(0.0, -2.5, 0.8, 0.8, 0.0, 0.5)))
    rng = np.random.default_rng(5)
    for _ in range(12):
        pose = Pose(*rng.uniform(-3, 3, 2), float(rng.uniform(2, 9)), 0.03, -0.02,
                    float(rng.uniform(-3, 3)))
        assert detector.detect(render_downward(world, pose, INFO, noise=3.0, rng=rng)) == []


def test_detection_is_placed_on_the_floor_within_a_tenth_of_a_metre(detector):
    world = WorldSpec(landmarks=(Landmark(3, 2.0, -1.0, 0.8),))
    for pose in (Pose(1.0, 0.0, 4.0, 0.05, -0.07, 0.4), Pose(3.5, -2.0, 8.0, -0.1, 0.05, 2.9)):
        (det,) = detector.detect(render_downward(world, pose, INFO))
        assert det.number == 3
        x, y = pixel_to_floor(det.u, det.v, INFO, pose)
        assert math.hypot(x - 2.0, y + 1.0) < 0.1


def test_yaw_in_image_follows_the_sticker(detector):
    world = WorldSpec(landmarks=(Landmark(7, 0.0, 0.0, 0.0),))  # "up" of the sticker = north
    for uav_yaw in (0.0, 1.0, 2.5, -2.0):
        pose = Pose(0.3, 0.2, 5.0, 0.0, 0.0, uav_yaw)
        (det,) = detector.detect(render_downward(world, pose, INFO))
        # image up = body forward, image right = body right: north is at pi - yaw from +u
        expected = math.pi - uav_yaw
        diff = (det.yaw_image - expected + math.pi) % (2 * math.pi) - math.pi
        assert abs(diff) < 0.15, (uav_yaw, det.yaw_image)


def test_refuses_a_bad_image_and_a_missing_model(detector, tmp_path):
    with pytest.raises(ValueError, match="uint8"):
        detector.detect(np.zeros((48, 64, 3), np.float32))
    with pytest.raises(FileNotFoundError, match="train perception"):
        DigitDetector(tmp_path / "none.onnx")


def test_sticker_found_and_placed_from_the_simulators_uav_camera(detector):
    from multibot.sim.simulator import Simulator
    from multibot.sim.world import RobotStart

    world = WorldSpec(landmarks=(Landmark(8, 1.0, 1.5, 2.0), Landmark(2, -1.5, -0.5, -0.7)),
                      robots=(RobotStart("uav", 0.0, 0.0, 0.4), RobotStart("ugv", -4.0, -4.0)))
    sim = Simulator(world, seed=3)
    team = sim_team(sim)
    team.uav.arm()
    team.uav.takeoff(6.0)
    team.clock.sleep(8.0)
    frame = team.uav.camera()
    assert frame is not None and frame.pose.z > 5.0
    found = {d.number: pixel_to_floor(d.u, d.v, frame.info, frame.pose)
             for d in detector.detect(frame.image)}
    assert set(found) == {2, 8}
    for mark in world.landmarks:  # from the estimated pose: a few cm of estimate error
        assert math.dist(found[mark.number], (mark.x, mark.y)) < 0.2


def test_with_the_pose_a_fragment_of_a_sticker_is_not_a_sticker(detector):
    from dataclasses import replace

    from multibot.robots.perception.detector import on_floor_square

    world = WorldSpec(landmarks=(Landmark(4, 0.5, 0.5, 0.3),))
    pose = Pose(0.0, 0.0, 5.0, 0.04, -0.03, 1.0)
    image = render_downward(world, pose, INFO)
    (det,) = detector.detect(image, INFO, pose)
    assert on_floor_square(det, INFO, pose)
    corners = np.asarray(det.corners)
    half = corners.copy()  # the outline of the sticker's one half
    half[1], half[2] = (corners[0] + corners[1]) / 2, (corners[3] + corners[2]) / 2
    assert not on_floor_square(replace(det, corners=tuple(map(tuple, half))), INFO, pose)
    higher = Pose(0.0, 0.0, 9.0, 0.04, -0.03, 1.0)  # the same pixels seen from the wrong height
    assert not on_floor_square(det, INFO, higher)
