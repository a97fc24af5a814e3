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


def test_the_car_then_the_car_is_one_car_the_best_for_the_whole_chain():
    plan = _allocate(Plan((Task("ugv", "goPosition", {"x": 2.0, "y": -1.0}),
                           Task("ugv", "goToNum", {"number": 3}))), landmarks={3: (-7.0, 7.0)})
    assert [t.robot for t in plan.tasks] == ["ugv2", "ugv2"]  # 9.2 m against 13.5 m, then one car
    assert "the same ugv as task 1" in plan.assigned[1]
    # a first task with no goal (take-off) ties; the chain's later search decides: uav2, near 5
    flight = Plan((Task("uav", "takeoff", {}), Task("uav", "searchNum", {"number": 5})))
    chained = _allocate(flight, landmarks={5: (6.0, 7.0)})
    assert [t.robot for t in chained.tasks] == ["uav2", "uav2"]
    assert "1 task(s) after it" in chained.assigned[0]
    alone = _allocate(Plan(flight.tasks[:1]), landmarks={5: (6.0, 7.0)})
    assert alone.tasks[0].robot == "uav1"  # the take-off alone: a tie, the first name


def test_a_chain_skips_other_robots_tasks_and_ends_at_a_named_robot():
    plan = _allocate(Plan((Task("uav", "takeoff", {}),
                           Task("ugv", "goPosition", {"x": 7.0, "y": -7.0}),
                           Task("uav", "searchNum", {"number": 5}),
                           Task("uav1", "goToPoint", {"x": 7.0, "y": 7.0}))),
                     landmarks={5: (7.0, 7.5)})
    assert [t.robot for t in plan.tasks] == ["uav2", "ugv2", "uav2", "uav1"]


def test_parallel_branches_are_not_a_chain():
    # two searches at once after one take-off: the first continues the chain, the second is free
    plan = _allocate(Plan((Task("uav", "takeoff", {}),
                           Task("uav", "searchNum", {"number": 4}, after=(0,)),
                           Task("uav", "searchNum", {"number": 5}, after=(0,)))))
    assert plan.tasks[0].robot == plan.tasks[1].robot != plan.tasks[2].robot
    both = Plan((Task("ugv", "goPosition", {"x": 1.0, "y": 1.0}, after=()),
                 Task("ugv", "goPosition", {"x": 2.0, "y": 2.0}, after=())))
    assert {t.robot for t in _allocate(both).tasks} == {"ugv1", "ugv2"}


def test_chains_follow_dependencies_and_ignore_named_robots_and_bad_indices():
    from multibot.core.allocate import chains

    seq = Plan((Task("uav", "takeoff", {}), Task("ugv", "goToUavLoc", {}),
                Task("uav", "land", {}), Task("uav2", "takeoff", {})))
    assert chains(seq, NAMES) == {2: 0}
    graph = Plan((Task("ugv", "goPosition", {"x": 1.0, "y": 1.0}, after=()),
                  Task("uav", "takeoff", {}, after=()),
                  Task("ugv", "goToNum", {"number": 3}, after=(0, 1)),
                  Task("ugv", "goPosition", {"x": 0.0, "y": 0.0}, after=(9,))))
    assert chains(graph, NAMES) == {2: 0}
