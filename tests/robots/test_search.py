"""UAV search details: the detector gets the frame's camera model and pose, a digit seen during
the climb is confirmed and hovered over where it was seen, and the search altitude follows the
detector's trusted sticker size."""

import math

import numpy as np

from multibot.core.dispatch import Dispatcher
from multibot.domain.landmarks import LandmarkLibrary
from multibot.domain.tasks import Plan, Task
from multibot.robots.interface import CameraImage, Pose
from multibot.robots.missions.search import SearchConfig, search_altitude
from multibot.robots.perception.worker import DetectionWorker
from tests.robots.fakes import FakeTeam, FakeUav, FakeWorld, fake_pixel_to_floor


def _frame(z: float = 5.0) -> CameraImage:
    return CameraImage(1.0, np.zeros((2, 2, 3), np.uint8), FakeUav.info, Pose(1.0, 2.0, z))


class _PoseDetector:
    def __init__(self) -> None:
        self.args: list[tuple] = []

    def detect(self, image, info=None, pose=None):
        self.args.append((info, pose))
        return []


class _ImageOnlyDetector:
    def __init__(self) -> None:
        self.calls = 0

    def detect(self, image):
        self.calls += 1
        return []


def test_the_worker_hands_camera_model_and_pose_to_a_detector_that_takes_them():
    det = _PoseDetector()
    worker = DetectionWorker(det)
    try:
        frame = _frame()
        assert worker.submit(frame).result(timeout=5.0) == []
    finally:
        worker.close()
    assert det.args == [(frame.info, frame.pose)]


def test_the_worker_calls_an_image_only_detector_with_the_image():
    det = _ImageOnlyDetector()
    worker = DetectionWorker(det)
    try:
        assert worker.submit(_frame()).result(timeout=5.0) == []
    finally:
        worker.close()
    assert det.calls == 1


def test_search_altitude_rises_as_the_trusted_sticker_size_falls():
    info = FakeUav.info
    low = search_altitude(info, SearchConfig(min_sticker_px=36.0), 0.5, 10.0)
    high = search_altitude(info, SearchConfig(min_sticker_px=28.0), 0.5, 10.0)
    assert math.isclose(low, 320.0 * 0.8 / 36.0) and math.isclose(high, 320.0 * 0.8 / 28.0)
    assert search_altitude(info, SearchConfig(min_sticker_px=10.0), 0.5, 10.0) == 9.5  # ceiling


def _search(library, mark: tuple[float, float]):
    fake = FakeTeam(FakeWorld(boxes=[], landmarks={5: mark}))
    d = Dispatcher(fake.team(), library, LandmarkLibrary(), detector=fake.detector(),
                   pixel_to_floor=fake_pixel_to_floor)
    try:
        [r] = d.execute(Plan((Task("uav", "searchNum", {"number": 5}),)))
    finally:
        d.close()
    return fake, r


def test_a_digit_seen_during_the_climb_is_hovered_over_below_the_search_altitude(library):
    start = FakeTeam(FakeWorld(boxes=[], landmarks={})).uav.pos[:2]
    mark = (start[0] + 1.0, start[1] + 0.5)  # in view soon after lift-off
    fake, r = _search(library, mark)
    assert r.success, r.reason
    assert math.dist(fake.uav.pos[:2], mark) < 0.3
    cruise = search_altitude(FakeUav.info, SearchConfig(), 0.5, 10.0)
    assert SearchConfig().clear_height - 0.2 <= fake.uav.pos[2] < cruise - 1.0


def test_a_digit_far_from_the_start_is_found_at_the_search_altitude(library):
    fake, r = _search(library, (7.0, -7.5))
    assert r.success, r.reason
    assert math.dist((r.data["x"], r.data["y"]), (7.0, -7.5)) < 0.3
    cruise = search_altitude(FakeUav.info, SearchConfig(), 0.5, 10.0)
    assert abs(fake.uav.pos[2] - cruise) < 0.3


def test_a_goto_brakes_on_the_profile_it_is_given():
    from multibot.robots.control.uav import UavConfig, UavPilot
    from multibot.robots.interface import FlightMode

    drone = FakeUav(0.0, 0.0)
    drone.mode, drone.pos = FlightMode.FLYING, [0.0, 0.0, 3.0]
    pilot = UavPilot(drone, UavConfig())
    pilot.begin_goto(3.0, 0.0, 3.0)
    pilot.step_goto()
    gentle = drone.sp[1][0]
    pilot.begin_goto(3.0, 0.0, 3.0, brake=4.0)
    pilot.step_goto()
    hard = drone.sp[1][0]
    assert math.isclose(gentle, math.sqrt(2 * 2.5 * 3.0)) and math.isclose(hard, 4.0)


def test_two_uavs_searching_together_each_cover_half_the_area():
    from multibot.robots.camera import default_camera_info
    from multibot.robots.missions.search import coverage, footprint

    cfg = SearchConfig()
    extent = footprint(default_camera_info(), 9.0)
    half = 19.7  # a 40 m site: several lanes each
    whole = coverage((-18.0, -18.0), half, extent, cfg)
    west = coverage((-18.0, -18.0), half, extent, cfg, part=(0, 2))
    east = coverage((18.0, -18.0), half, extent, cfg, part=(1, 2))

    def length(pts):
        return sum(math.dist(a, b) for a, b in zip(pts, pts[1:], strict=False))

    assert max(x for x, _ in west) < 0.0 < min(x for x, _ in east)
    # each strip's pattern is about half the whole one (whole lanes: it cannot be less)
    for part in (west, east):
        assert 0.4 < length(part) / length(whole) < 0.6
    # and together they still see every point of the arena: lanes reach the strip edges
    half_w = extent[0] / 2
    assert max(x for x, _ in west) + half_w > 0.0 and min(x for x, _ in east) - half_w < 0.0
    assert coverage((-18.0, -18.0), half, extent, cfg, part=(0, 1)) == whole


class _SlowDetector:
    """The packaged digit detector on a loaded machine: each frame takes ``delay`` [s] of wall
    time, more than the search's frame period at the pace the simulator runs."""

    def __init__(self, delay: float) -> None:
        from multibot.robots.perception.detector import DigitDetector

        self.detector, self.delay = DigitDetector(), delay

    def detect(self, image, info=None, pose=None):
        import time

        time.sleep(self.delay)
        return self.detector.detect(image, info, pose)


def test_a_split_search_ends_when_detection_runs_behind_the_frames_in_real_time():
    """Two UAVs split the arena for one digit with asynchronous detection (as over ROS 2) that
    is slower than the frames come (20 ms of wall time per frame at x20, the detector 60 ms):
    the finder's second look must end with the detections of a frame taken since, not wait for
    a moment with no frame in flight (which never came: both searches timed out at 180 s)."""
    from multibot.app.robots import open_robots
    from multibot.domain.competency import default_library
    from multibot.robots.layer import LayerConfig
    from multibot.sim.worldgen import generate_world

    world = generate_world(0, fleet={"uav": 2, "ugv": 2})
    number = 4  # the digit of bench missions' split scenario on seed 0
    backend = open_robots("sim", world, seed=0, realtime_factor=20.0)
    library = default_library().for_site(world.site).for_fleet(backend.team.robots)
    plan = Plan((Task("uav1", "searchNum", {"number": number}),
                 Task("uav2", "searchNum", {"number": number}, after=())))
    with Dispatcher(backend.team, library, LandmarkLibrary(), site=world.site,
                    detector=_SlowDetector(0.06),
                    config=LayerConfig(sync_detection=False)) as dispatcher:
        try:
            t0 = backend.team.clock.now()
            results = dispatcher.execute(plan)
            took = backend.team.clock.now() - t0
        finally:
            backend.close()
    assert [r.status.value for r in results] == ["succeeded", "succeeded"], \
        [r.reason for r in results]
    assert sum("found_by" in r.data for r in results) == 1  # one found it, the other stopped
    mark = world.landmark(number)
    assert all(math.dist((r.data["x"], r.data["y"]), (mark.x, mark.y)) < 0.5 for r in results)
    assert took < 60.0
