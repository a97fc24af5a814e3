"""land, returnToStart and hold on the kinematic test double, checked against its true state."""

import math

from multibot.domain.tasks import Plan, Task, TaskStatus
from multibot.robots.interface import FlightMode


def run(d, *tasks):
    return d.execute(Plan(tuple(Task(*t) for t in tasks)))


def test_uav_lands_where_it_is(dispatcher, fake):
    results = run(dispatcher, ("uav", "goToPoint", {"x": 3.0, "y": 2.0}), ("uav", "land", {}))
    assert [r.success for r in results] == [True, True], results[-1].reason
    assert fake.uav.mode == FlightMode.LANDED and fake.uav.pos[2] < 0.2
    assert math.dist(fake.uav.pos[:2], (3.0, 2.0)) < 0.4


def test_land_while_landed_succeeds_without_moving(dispatcher, fake):
    before = tuple(fake.uav.pos)
    [r] = run(dispatcher, ("uav", "land", {}))
    assert r.success and tuple(fake.uav.pos) == before


def test_uav_return_to_start_climbs_flies_home_and_lands(dispatcher, fake):
    home = tuple(fake.uav.pos[:2])
    results = run(dispatcher, ("uav", "goToPoint", {"x": 6.0, "y": 5.0, "z": 2.0}),
                  ("uav", "returnToStart", {}))
    assert [r.success for r in results] == [True, True], results[-1].reason
    assert math.dist(fake.uav.pos[:2], home) < 0.3
    assert fake.uav.mode == FlightMode.LANDED and fake.uav.pos[2] < 0.2


def test_ugv_return_to_start_drives_back(dispatcher, fake):
    home = (fake.ugv.x, fake.ugv.y)
    results = run(dispatcher, ("ugv", "goPosition", {"x": -5.0, "y": 2.0}),
                  ("ugv", "returnToStart", {}))
    assert [r.success for r in results] == [True, True], results[-1].reason
    assert math.dist((fake.ugv.x, fake.ugv.y), home) < 0.35
    assert fake.ugv.collisions == 0


def test_hold_waits_the_time_asked_and_stays_put(dispatcher, fake):
    [up] = run(dispatcher, ("uav", "takeoff", {"altitude": 3.0}))
    assert up.success
    before = tuple(fake.uav.pos)
    [r] = run(dispatcher, ("uav", "hold", {"seconds": 4.0}))
    assert r.status is TaskStatus.SUCCEEDED
    assert 4.0 <= r.finished - r.started < 4.3
    assert math.dist(fake.uav.pos, before) < 0.1
    [g] = run(dispatcher, ("ugv", "hold", {"seconds": 2.0}))
    assert g.success and 2.0 <= g.finished - g.started < 2.3


def test_hold_outside_its_range_is_refused_before_anything_moves(dispatcher, fake):
    plan = Plan((Task("uav", "hold", {"seconds": 5000.0}),))
    assert "seconds" in (dispatcher.vet(plan).error or "")
    assert run(dispatcher, ("uav", "hold", {"seconds": 5000.0})) == []
    assert fake.uav.mode == FlightMode.LANDED
