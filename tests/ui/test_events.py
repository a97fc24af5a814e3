"""The mission log: ordering, bounds, waiting readers."""

import threading

import pytest

from multibot.ui.events import EventLog


def test_events_are_numbered_in_order_and_read_after_a_seq():
    log = EventLog()
    a = log.append("command", "UAV take off")
    b = log.append("task", "Obtained the task, executing.")
    assert (a.seq, b.seq) == (1, 2)
    assert [e.text for e in log.since(1)] == ["Obtained the task, executing."]
    assert log.last_seq == 2
    assert log.find("command")[0].to_dict()["text"] == "UAV take off"


def test_log_keeps_only_the_newest_events():
    log = EventLog(capacity=3)
    for i in range(5):
        log.append("info", f"line {i}")
    assert [e.text for e in log.since(0)] == ["line 2", "line 3", "line 4"]
    assert log.last_seq == 5


def test_unknown_level_is_refused():
    with pytest.raises(ValueError, match="unknown level"):
        EventLog().append("info", "x", level="loud")


def test_wait_wakes_up_when_another_thread_appends():
    log = EventLog()
    timer = threading.Timer(0.05, lambda: log.append("done", "Mission complete"))
    timer.start()
    got = log.wait(0, timeout=5)
    timer.join()
    assert [e.text for e in got] == ["Mission complete"]
    assert log.wait(log.last_seq, timeout=0.01) == []
