"""A command's life: overrides, progress of search and drive, the closing line."""

import pytest

from multibot.domain.tasks import Plan, Task
from multibot.ui.mission import Job, override_action, summary


@pytest.mark.parametrize("text,action", [("stop", "stop"), ("STOP!", "stop"), ("halt.", "stop"),
                                         ("please stop", "stop"), ("all robots hold", "hold"),
                                         ("land now", "land"), ("stop at the wall", None),
                                         ("UAV take off", None), ("", None)])
def test_override_words(text, action):
    assert override_action(text) == action


def test_search_progress_counts_waypoints_passed():
    job = Job("find 5", "test")
    job.on_event("task", "uav", "searchNum", {"params": {"number": 5}}, {"x": 0, "y": 0})
    assert job.task == "uav.searchNum(number=5)" and job.searching and job.index == 1
    job.on_event("message", "uav", "searchNum", {"waypoints": [[0, 0], [4, 0], [4, 4], [0, 4]]},
                 {"x": 0, "y": 0})
    job.track({"uav": {"x": 0.2, "y": 0.1}, "ugv": {"x": 0, "y": 0}})
    assert job.progress == 0.25
    job.track({"uav": {"x": 4.0, "y": 0.5}, "ugv": {"x": 0, "y": 0}})
    assert job.progress == 0.5


def test_drive_progress_never_goes_back_and_replans_keep_the_start():
    job = Job("go", "test")
    job.on_event("task", "ugv", "goPosition", {"params": {"x": 10, "y": 0}}, {"x": 0, "y": 0})
    job.on_event("path", "ugv", "goPosition", {"path": [[0, 0], [10, 0]]}, {"x": 0, "y": 0})
    job.track({"uav": {"x": 0, "y": 0}, "ugv": {"x": 5.0, "y": 0.0}})
    assert job.progress == pytest.approx(0.5)
    job.on_event("path", "ugv", "goPosition", {"path": [[5, 0], [10, 0.2]]}, {"x": 5, "y": 0})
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
    job.on_event("task", "uav", "searchNum", {"params": {"number": 2}}, {"x": 0, "y": 0})
    job.on_event("progress", "uav", "searchNum", {"waypoint": 3, "waypoints": 12}, {})
    assert job.progress == 0.25
    job.on_event("task", "ugv", "goToNum", {"params": {"number": 2}}, {"x": 0, "y": 0})
    assert job.progress is None
    job.on_event("progress", "ugv", "goToNum", {"remaining": 8.0}, {})
    job.on_event("progress", "ugv", "goToNum", {"remaining": 2.0}, {})
    assert job.progress == pytest.approx(0.75)
