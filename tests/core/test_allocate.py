"""Allocation: a task for a robot type goes to the robot of that type that can finish it soonest."""

from multibot.core.allocate import allocate
from multibot.domain.tasks import Plan, Task

NAMES = ["uav1", "uav2", "ugv1", "ugv2"]
POSES = {"uav1": (-8.0, -8.0), "uav2": (8.0, 8.0), "ugv1": (-8.0, 8.0), "ugv2": (8.0, -8.0)}


def _allocate(plan, busy=frozenset(), landmarks=None):
    from multibot.domain.competency import default_library

    marks = landmarks or {}
    return allocate(plan, default_library(), NAMES, POSES.get, marks.get, frozenset(busy))


def test_the_nearest_idle_robot_of_the_type_gets_the_task_and_the_plan_says_why():
    plan = _allocate(Plan((Task("uav", "goToPoint", {"x": 6.0, "y": 7.0}),
                           Task("ugv", "goPosition", {"x": -6.0, "y": 6.0}))))
    assert [t.robot for t in plan.tasks] == ["uav2", "ugv1"]
    assert len(plan.assigned) == 2 and "uav2" in plan.assigned[0]
    assert plan.to_dict()["assigned"] == list(plan.assigned)


def test_a_known_landmark_is_the_goal_of_a_search_and_a_drive_to_it():
    plan = _allocate(Plan((Task("uav", "searchNum", {"number": 3}),
                           Task("ugv", "goToNum", {"number": 3}))),
                     landmarks={3: (6.0, -2.0)})
    assert [t.robot for t in plan.tasks] == ["uav2", "ugv2"]  # 10.2 m against 15.2 m; 6.3 m
    unknown = _allocate(Plan((Task("uav", "searchNum", {"number": 3}),)))
    assert unknown.tasks[0].robot == "uav1"  # nothing to tell them apart: the first name


def test_a_busy_robot_is_passed_over_and_a_second_task_goes_to_the_other_robot():
    plan = _allocate(Plan((Task("uav", "goToPoint", {"x": 7.0, "y": 7.0}),)), busy={"uav2"})
    assert plan.tasks[0].robot == "uav1"
    both = _allocate(Plan((Task("uav", "searchNum", {"number": 4}),
                           Task("uav", "searchNum", {"number": 5}, after=()))))
    assert {t.robot for t in both.tasks} == {"uav1", "uav2"}  # in parallel: one each


def test_named_robots_and_a_plan_of_one_uav_and_one_ugv_are_left_as_they_are():
    plan = Plan((Task("uav1", "takeoff", {}), Task("ugv2", "goToUavLoc", {})))
    assert _allocate(plan) is plan
    from multibot.domain.competency import default_library

    simple = Plan((Task("uav", "searchNum", {"number": 3}), Task("ugv", "goToNum", {"number": 3})))
    out = allocate(simple, default_library(), ["uav", "ugv"], POSES.get, {}.get)
    assert out is simple and out.to_dict() == {"tasks": [t.to_dict() for t in simple.tasks]}
    assert "after" not in out.to_dict()["tasks"][0]
