import math

import pytest

from multibot.core.validate import LimitError, to_number, validate_task, validate_tasks
from multibot.domain.errors import ValidationError
from multibot.domain.tasks import Task


def ok(library, robot, task, **params):
    return validate_task(Task(robot, task, params), library)


def test_valid_tasks_come_back_canonical_and_typed(library):
    assert ok(library, "drone", "searchnum", number=3.0) == Task("uav", "searchNum", {"number": 3})
    t = ok(library, "UGV", "goPosition", x=2, y="-3.5")
    assert t == Task("ugv", "goPosition", {"x": 2.0, "y": -3.5})
    assert all(isinstance(v, float) for v in t.params.values())
    assert ok(library, "uav", "takeoff", altitude=None) == Task("uav", "takeoff", {})
    h = library.arena.half_extent
    assert ok(library, "uav", "goToPoint", x=h, y=-h).params == {"x": h, "y": -h}


@pytest.mark.parametrize(("robot", "task", "params", "match", "limit"), [
    ("boat", "goPosition", {"x": 1, "y": 1}, "unknown robot 'boat'", False),
    ("uav", "dance", {}, "uav has no task 'dance'", False),
    ("uav", "searchNums", {"number": 1}, "did you mean 'searchNum'", False),
    ("ugv", "takeoff", {}, "ground robot and cannot fly", True),
    ("ugv", "goToPoint", {"x": 1, "y": 1}, "ground robot and cannot fly", True),
    ("ugv", "goPosition", {"x": 1, "y": 1, "z": 3}, "ground robot and cannot fly", True),
    ("uav", "goToPoint", {"x": 1}, "missing parameter.*y", False),
    ("uav", "searchNum", {"number": 3, "color": 1}, "unexpected parameter.*color", False),
    ("uav", "searchNum", {}, "missing parameter.*number", False),
    ("uav", "searchNum", {"number": 0}, "outside 1-9", True),
    ("ugv", "goToNum", {"number": 12}, "outside 1-9", True),
    ("uav", "searchNum", {"number": 2.5}, "whole number", False),
    ("uav", "searchNum", {"number": True}, "not a boolean", False),
    ("uav", "searchNum", {"number": "three"}, "got the text", False),
    ("uav", "searchNum", {"number": [3]}, "got list", False),
    ("uav", "goToPoint", {"x": math.nan, "y": 0}, "finite", False),
    ("uav", "goToPoint", {"x": 0, "y": math.inf}, "finite", False),
    ("uav", "goToPoint", {"x": 15, "y": 0}, "outside the arena", True),
    ("ugv", "goPosition", {"x": 0, "y": -9.9}, "outside the arena", True),
    ("uav", "takeoff", {"altitude": 12}, "outside 0.5-10|above the ceiling", True),
    ("uav", "goToPoint", {"x": 0, "y": 0, "z": 0.1}, "outside 0.5-10|below the minimum", True),
    ("uav", "goToPoint", {"x": 1e300, "y": 0}, "out of any range", True),
])
def test_refusals_have_reasons(library, robot, task, params, match, limit):
    with pytest.raises(ValidationError, match=match) as info:
        validate_task(Task(robot, task, params), library)
    assert isinstance(info.value, LimitError) is limit
    assert info.value.reason


def test_the_ceiling_comes_from_the_robot_limits(library):
    # a library whose parameter range is wider than the robot's ceiling: the ceiling still holds
    data = library.to_dict()
    data["robots"]["uav"]["tasks"]["takeoff"]["params"]["altitude"]["max"] = 50
    data["robots"]["uav"]["limits"]["altitude_max"] = 8
    from multibot.domain.competency import parse_library

    wide = parse_library(data)
    assert validate_task(Task("uav", "takeoff", {"altitude": 8}), wide).params["altitude"] == 8
    with pytest.raises(LimitError, match="above the ceiling of 8 m"):
        validate_task(Task("uav", "takeoff", {"altitude": 9}), wide)


def test_the_first_bad_task_refuses_the_plan_and_is_named(library):
    plan = [Task("uav", "takeoff", {}), Task("ugv", "goToNum", {"number": 10})]
    with pytest.raises(ValidationError, match=r"task 2 \(ugv.goToNum\)"):
        validate_tasks(plan, library)
    with pytest.raises(ValidationError, match="no tasks"):
        validate_tasks([], library)


@pytest.mark.parametrize(("value", "number"), [("3", 3), (" -2.5 ", -2.5), ("1e1", 10.0), (4, 4)])
def test_numeric_coercion(value, number):
    assert to_number(value, "v") == number


@pytest.mark.parametrize("value", ["", "3 m", "0x10", "nan", "inf", "1" * 40, None, {}])
def test_not_numbers(value):
    with pytest.raises(ValidationError):
        to_number(value, "v")


def test_a_fleet_names_its_robots_and_a_type_is_left_for_the_core_to_allocate():
    from multibot.domain.competency import default_library

    lib = default_library().for_fleet(["uav1", "uav2", "ugv1", "ugv2"])
    assert validate_task(Task("uav2", "takeoff", {}), lib).robot == "uav2"
    assert validate_task(Task("drone 2", "takeoff", {}), lib).robot == "uav2"
    assert validate_task(Task("drone", "takeoff", {}), lib).robot == "uav"
    with pytest.raises(ValidationError, match="uav1, uav2"):
        validate_task(Task("uav3", "takeoff", {}), lib)
    with pytest.raises(ValidationError, match="the UAVs here are uav"):
        validate_task(Task("uav2", "takeoff", {}), default_library())


def test_after_names_earlier_tasks_only():
    tasks = [Task("uav", "takeoff", {}), Task("ugv", "goToUavLoc", {}, after=(0, 0))]
    assert validate_tasks(tasks, _lib())[1].after == (0,)
    assert validate_tasks([Task("uav", "takeoff", {}, after=())], _lib())[0].after == ()
    for bad in ((1,), (5,), (-1,), ("0",), (True,)):
        with pytest.raises(ValidationError, match="after"):
            validate_tasks([tasks[0], Task("ugv", "goToUavLoc", {}, after=bad)], _lib())


def _lib():
    from multibot.domain.competency import default_library

    return default_library()
