"""A command's life: progress of search and drive from typed events, the closing line."""

import pytest

from multibot.domain.tasks import Plan, Task
from multibot.robots.events import (
    GoalProgress,
    PathPlanned,
    SearchRoute,
    TaskStarted,
    WaypointProgress,
)
from multibot.ui.mission import Job, summary


def _started(robot, task, **params):
    return TaskStarted(robot=robot, task=task, code=Task(robot, task, params))


def test_search_progress_counts_waypoints_passed():
    job = Job("find 5", "test")
    job.on_event(_started("uav", "searchNum", number=5), {"x": 0, "y": 0})
    assert job.task == "uav.searchNum(number=5)" and job.searching and job.index == 1
    assert job.code == Task("uav", "searchNum", {"number": 5})
    job.on_event(SearchRoute(robot="uav", task="searchNum", number=5, altitude=9.0,
                             waypoints=((0, 0), (4, 0), (4, 4), (0, 4))), {"x": 0, "y": 0})
    job.track({"uav": {"x": 0.2, "y": 0.1}, "ugv": {"x": 0, "y": 0}})
    assert job.progress == 0.25
    job.track({"uav": {"x": 4.0, "y": 0.5}, "ugv": {"x": 0, "y": 0}})
    assert job.progress == 0.5


def test_drive_progress_never_goes_back_and_replans_keep_the_start():
    job = Job("go", "test")
    job.on_event(_started("ugv", "goPosition", x=10, y=0), {"x": 0, "y": 0})
    job.on_event(PathPlanned(robot="ugv", path=((0, 0), (10, 0))), {"x": 0, "y": 0})
    job.track({"uav": {"x": 0, "y": 0}, "ugv": {"x": 5.0, "y": 0.0}})
    assert job.progress == pytest.approx(0.5)
    job.on_event(PathPlanned(robot="ugv", path=((5, 0), (10, 0.2))), {"x": 5, "y": 0})
    job.track({"uav": {"x": 0, "y": 0}, "ugv": {"x": 4.0, "y": 3.0}})  # detour: further away
    assert job.progress == pytest.approx(0.5)


def test_summary_names_the_found_landmark_or_the_failure():
    plan = Plan((Task("uav", "searchNum", {"number": 6}), Task("ugv", "goToNum", {"number": 6})))
    found = {"task": "searchNum", "success": True, "number": 6, "x": -4.92, "y": -6.84}
    ok, text = summary(plan, [found, {"task": "goToNum", "success": True}], 23.8)
    assert ok and text == "Mission complete in 23.8 s: found number 6 at (-4.92, -6.84)."
    ok, text = summary(plan, [found, {"task": "goToNum", "success": False,
                                      "reason": "stopped by the operator"}], 5.0)
    assert not ok and "stopped by the operator" in text


def test_the_robot_layers_progress_events_drive_the_indicator():
    job = Job("find", "test")
    job.on_event(_started("uav", "searchNum", number=2), {"x": 0, "y": 0})
    job.on_event(WaypointProgress(robot="uav", waypoint=3, waypoints=12), {})
    assert job.progress == 0.25
    job.on_event(_started("ugv", "goToNum", number=2), {"x": 0, "y": 0})
    assert job.progress is None
    job.on_event(GoalProgress(robot="ugv", x=0, y=0, yaw=0, remaining=8.0), {})
    job.on_event(GoalProgress(robot="ugv", x=6, y=0, yaw=0, remaining=2.0), {})
    assert job.progress == pytest.approx(0.75)
