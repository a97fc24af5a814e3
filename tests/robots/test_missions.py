"""The six tasks on the kinematic test double: outcomes checked against its true state."""

import math

from multibot.domain.tasks import Plan, Task, TaskStatus
from multibot.robots.events import Note, PathPlanned, SearchRoute
from multibot.robots.interface import FlightMode
from multibot.robots.missions.search import SearchConfig, coverage, footprint
from tests.robots.conftest import MARKS
from tests.robots.fakes import FakeUav


def run(d, *tasks):
    return d.execute(Plan(tuple(Task(*t) for t in tasks)))


def test_takeoff_reaches_the_altitude(dispatcher, fake):
    [r] = run(dispatcher, ("uav", "takeoff", {"altitude": 4.0}))
    assert r.status is TaskStatus.SUCCEEDED
    assert fake.uav.mode == FlightMode.FLYING and abs(fake.uav.pos[2] - 4.0) < 0.3


def test_go_to_point_while_landed_takes_off_by_itself(dispatcher, fake):
    [r] = run(dispatcher, ("uav", "goToPoint", {"x": 3.0, "y": -2.0}))
    assert r.success, r.reason
    assert math.dist(fake.uav.pos[:2], (3.0, -2.0)) < 0.3 and fake.uav.pos[2] > 2.5
    assert any("taking off" in e.message for e in dispatcher.test_events)
    assert fake.uav.max_speed_seen <= 4.0 + 0.05


def test_go_position_drives_around_the_boxes_without_collision(dispatcher, fake):
    [r] = run(dispatcher, ("ugv", "goPosition", {"x": 7.0, "y": 2.0}))
    assert r.success, r.reason
    assert math.dist((fake.ugv.x, fake.ugv.y), (7.0, 2.0)) < 0.35
    assert fake.ugv.collisions == 0
    assert fake.ugv.max_speed_seen <= 1.5 + 1e-9
    paths = [e for e in dispatcher.test_events if isinstance(e, PathPlanned)]
    assert paths and len(paths[0].path) >= 3  # it had to bend around a box


def test_search_stores_every_digit_seen_and_hovers_over_the_target(dispatcher, fake):
    [r] = run(dispatcher, ("uav", "searchNum", {"number": 6}))
    assert r.success, r.reason
    assert math.dist((r.data["x"], r.data["y"]), MARKS[6]) < 0.3
    assert math.dist(fake.uav.pos[:2], MARKS[6]) < 0.3
    msgs = [e.message for e in dispatcher.test_events if isinstance(e, Note | SearchRoute)]
    assert "Searching for target…" in msgs
    assert any(m.startswith("Searching for target with coordinates") for m in msgs)


def test_a_known_landmark_is_not_searched_again(dispatcher, fake):
    dispatcher.landmarks.add(3, *MARKS[3], "uav")
    [r] = run(dispatcher, ("uav", "searchNum", {"number": 3}))
    assert r.success
    msgs = [e.message for e in dispatcher.test_events]
    assert "Searching for target…" not in msgs  # no coverage pattern flown
    assert any(m.startswith("Number 3 is known") for m in msgs)
    assert math.dist(fake.uav.pos[:2], MARKS[3]) < 0.3


def test_search_for_a_digit_not_in_the_arena_fails_with_the_reason(dispatcher, fake):
    [r] = run(dispatcher, ("uav", "searchNum", {"number": 2}))
    assert r.status is TaskStatus.FAILED
    assert "not found" in r.reason
    assert {n for n in MARKS if n in dispatcher.landmarks} == set(MARKS)  # all seen on the way


def test_ugv_reaches_below_the_uav(dispatcher, fake):
    results = run(dispatcher, ("uav", "goToPoint", {"x": 6.0, "y": 0.0}), ("ugv", "goToUavLoc", {}))
    assert [r.success for r in results] == [True, True]
    assert math.dist((fake.ugv.x, fake.ugv.y), fake.uav.pos[:2]) < 0.4


def test_go_to_uav_loc_refuses_a_point_inside_a_box(dispatcher, fake):
    results = run(dispatcher, ("uav", "goToPoint", {"x": -2.0, "y": -5.0}),
                  ("ugv", "goToUavLoc", {}))
    assert results[0].success
    # the UGV has not seen that box's interior yet: it may start, but never reaches it
    assert not results[1].success
    assert "obstacle" in results[1].reason or "path" in results[1].reason
    assert fake.ugv.collisions == 0


def test_go_to_num_of_an_unknown_digit_triggers_the_search(dispatcher, fake):
    [r] = run(dispatcher, ("ugv", "goToNum", {"number": 8}))
    assert r.success, r.reason
    assert r.data["searched"] is True
    assert math.dist((fake.ugv.x, fake.ugv.y), MARKS[8]) < 0.45
    assert any("not known yet" in e.message for e in dispatcher.test_events)


def test_coverage_pattern_sees_the_whole_arena():
    info = FakeUav.info
    cfg = SearchConfig()
    ext = footprint(info, 7.0)
    assert math.isclose(ext[0], 7.0 * 480 / 320, rel_tol=1e-6)
    assert math.isclose(ext[1], 7.0 * 640 / 320, rel_tol=1e-6)
    pts = coverage((-8.0, -8.0), 9.7, ext, cfg)
    inset = 0.8 * math.sqrt(2) + cfg.margin
    # every floor point lies, with a whole sticker around it, in the footprint of some point
    # of the route (frames are taken all along it)
    route = [(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
             for a, b in zip(pts, pts[1:], strict=False)
             for t in (i / 20 for i in range(21))] + pts[-1:]
    for gx in range(-9, 10):
        for gy in range(-9, 10):
            assert any(abs(gx - x) <= (ext[0] - inset) / 2 + 1e-6
                       and abs(gy - y) <= (ext[1] - inset) / 2 + 1e-6 for x, y in route)


def test_a_sighting_not_confirmed_on_a_second_look_is_dropped(fake, library):
    from multibot.core.dispatch import Dispatcher
    from multibot.domain.landmarks import LandmarkLibrary
    from tests.robots.fakes import FakeDetection, fake_pixel_to_floor

    real = fake.detector()

    class Spurious:
        calls = 0

        def detect(self, image):
            self.calls += 1
            out = real.detect(image)
            if self.calls == 3:  # a false "6" in the middle of one frame
                out.append(FakeDetection(6, 0.99, 320.0, 240.0, 40.0))
            return out

    d = Dispatcher(fake.team(), library, LandmarkLibrary(), detector=Spurious(),
                   pixel_to_floor=fake_pixel_to_floor)
    try:
        [r] = d.execute(Plan((Task("uav", "searchNum", {"number": 6}),)))
    finally:
        d.close()
    assert r.success, r.reason
    assert math.dist((r.data["x"], r.data["y"]), MARKS[6]) < 0.3


def test_ugv_replans_when_the_map_shows_a_hidden_box(library):
    from multibot.core.dispatch import Dispatcher
    from multibot.domain.landmarks import LandmarkLibrary
    from tests.robots.fakes import FakeTeam, FakeWorld

    # the second box hides behind the first as seen from the start
    world = FakeWorld(boxes=[(-6.0, -8.6, -5.4, -7.4), (-1.0, -9.6, 0.0, -6.4)])
    fake = FakeTeam(world, ugv_start=(-8.0, -8.0, 0.0))
    events = []
    d = Dispatcher(fake.team(), library, LandmarkLibrary(), on_event=events.append)
    try:
        first = []
        d.layer.ugv.update()
        hidden = d.layer.ugv.costmap().clearance_at(-1.0, -8.0)
        first.append(hidden)
        [r] = d.execute(Plan((Task("ugv", "goPosition", {"x": 4.0, "y": -8.0}),)))
    finally:
        d.close()
    assert first[0] > 1.0  # not in the map at the start
    assert r.success, r.reason
    assert math.dist((fake.ugv.x, fake.ugv.y), (4.0, -8.0)) < 0.35
    assert fake.ugv.collisions == 0
    replans = [e.replans for e in events if isinstance(e, PathPlanned)]
    assert max(replans) >= 1


def test_search_with_detection_not_awaited_real_time_mode(fake, library):
    from multibot.core.dispatch import Dispatcher
    from multibot.domain.landmarks import LandmarkLibrary
    from multibot.robots.layer import LayerConfig
    from tests.robots.fakes import fake_pixel_to_floor

    d = Dispatcher(fake.team(), library, LandmarkLibrary(), detector=fake.detector(),
                   pixel_to_floor=fake_pixel_to_floor, config=LayerConfig(sync_detection=False))
    try:
        [r] = d.execute(Plan((Task("uav", "searchNum", {"number": 3}),)))
    finally:
        d.close()
    assert r.success, r.reason
    assert math.dist((r.data["x"], r.data["y"]), MARKS[3]) < 0.4
