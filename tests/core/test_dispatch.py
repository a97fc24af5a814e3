"""Dispatch: order, failure stop, refusal before motion, pre-emption from another thread."""

import threading
import time

import pytest

from multibot.core.dispatch import Dispatcher
from multibot.domain.landmarks import LandmarkLibrary
from multibot.domain.tasks import Plan, Task, TaskStatus
from multibot.robots.events import PlanDone, PlanStarted, Stopped, TaskStarted
from multibot.robots.missions.base import TaskHandler
from tests.robots.fakes import FakeTeam, FakeWorld, fake_pixel_to_floor


@pytest.fixture
def setup(library):
    fake = FakeTeam(FakeWorld(boxes=[(2.0, -2.0, 4.0, 8.0)], landmarks={5: (6.0, 6.0)}))
    events = []
    d = Dispatcher(fake.team(), library, LandmarkLibrary(), detector=fake.detector(),
                   pixel_to_floor=fake_pixel_to_floor, on_event=events.append)
    yield d, fake, events
    d.close()


def test_tasks_run_in_order_each_after_the_previous_completes(setup):
    d, fake, events = setup
    plan = Plan((Task("uav", "takeoff", {"altitude": 2.0}),
                 Task("uav", "goToPoint", {"x": -6, "y": -6}),
                 Task("ugv", "goPosition", {"x": -6.0, "y": -4.0})))
    results = d.execute(plan)
    assert [r.task.task for r in results] == ["takeoff", "goToPoint", "goPosition"]
    assert all(r.success for r in results)
    for a, b in zip(results, results[1:], strict=False):
        assert a.finished <= b.started
    assert isinstance(events[0], PlanStarted)
    assert events[0].message == "Obtained the task, executing."
    assert isinstance(events[-1], PlanDone) and events[-1].success is True
    assert [e.code for e in events if isinstance(e, TaskStarted)] == list(plan.tasks)


def test_a_failed_task_stops_the_rest_and_says_why(setup):
    d, fake, _ = setup
    plan = Plan((Task("uav", "searchNum", {"number": 9}), Task("ugv", "goToUavLoc", {})))
    results = d.execute(plan)
    assert len(results) == 1
    assert results[0].status is TaskStatus.FAILED
    assert "number 9 was not found" in results[0].reason
    assert (fake.ugv.x, fake.ugv.y) == (-8, -8)  # the UGV never moved


@pytest.mark.parametrize("task, why", [
    (Task("uav", "goToPoint", {"x": 3, "y": 2, "z": 12.0}), "ceiling"),
    (Task("uav", "takeoff", {"altitude": 0.1}), "below the minimum"),
    (Task("ugv", "goPosition", {"x": 15.0, "y": 0.0}), "geofence"),
    (Task("ugv", "fly", {}), "no such robot task"),
    (Task("ugv", "goToNum", {"number": 12}), "outside"),
    (Task("uav", "goToPoint", {"x": 1, "y": 1, "speed": 9.0}), "unknown parameter"),
])
def test_a_refused_task_refuses_the_whole_plan_and_nothing_moves(setup, task, why):
    d, fake, events = setup
    plan = Plan((Task("ugv", "goPosition", {"x": -6.0, "y": -6.0}), task))
    vetted = d.vet(plan)
    assert vetted.tasks == plan.tasks and vetted.error is not None
    assert why in vetted.error and vetted.error.startswith(f"task 2 ({task.robot}.{task.task}")
    assert d.execute(plan) == []
    assert isinstance(events[-1], PlanDone) and not events[-1].success
    assert events[-1].message == f"Refused: {vetted.error}"
    assert (fake.ugv.x, fake.ugv.y) == (-8, -8) and fake.uav.pos[2] == 0.0
    assert fake.clock.t == 0.0


def test_a_plan_the_planner_refused_moves_nothing(setup):
    d, fake, events = setup
    assert d.execute(Plan(error="the UGV cannot fly")) == []
    assert "the UGV cannot fly" in events[-1].message
    assert fake.clock.t == 0.0


def test_stop_from_another_thread_preempts_at_once(setup):
    d, fake, events = setup
    started = threading.Event()
    real_sleep = fake.clock.sleep

    def paced(duration):  # give the other thread a chance, as a real-time sim would
        started.set()
        real_sleep(duration)
        time.sleep(0.001)

    fake.clock.sleep = paced
    out = {}
    worker = threading.Thread(target=lambda: out.setdefault("r", d.execute(Plan((
        Task("ugv", "goPosition", {"x": 7.0, "y": 2.0}), Task("uav", "takeoff", {}))))))
    worker.start()
    assert started.wait(5.0)
    time.sleep(0.05)
    d.stop()
    t_stop = fake.clock.t
    worker.join(10.0)
    assert not worker.is_alive()
    results = out["r"]
    assert len(results) == 1 and results[0].status is TaskStatus.PREEMPTED
    assert "stopped" in results[0].reason
    assert fake.ugv.v == 0.0 and fake.ugv.w == 0.0
    assert fake.clock.t - t_stop <= 0.051  # at most the control step under way
    assert fake.uav.pos[2] == 0.0  # the second task never ran
    assert any(isinstance(e, Stopped) and e.action == "stop" for e in events)


def test_land_override_lands_the_uav(setup):
    d, fake, _ = setup
    assert d.execute(Plan((Task("uav", "takeoff", {"altitude": 2.0}),)))[0].success
    assert d.override("Land now!")
    assert not d.override("land at the number 3")
    for _ in range(100):
        fake.clock.sleep(0.05)
    assert fake.uav.pos[2] < 0.05


def test_override_words():
    class Probe(Dispatcher):
        def __init__(self):
            self.calls = []

        def stop(self):
            self.calls.append("stop")

        def hold(self):
            self.calls.append("hold")

        def land(self):
            self.calls.append("land")

    p = Probe()
    for text in ("stop", "STOP!", "please stop.", "hold", "land", "emergency stop"):
        assert Dispatcher.override(p, text)
    assert not Dispatcher.override(p, "stop at the number 3 and land")
    assert p.calls == ["stop", "stop", "stop", "hold", "land", "stop"]


def test_a_second_handler_for_the_same_task_is_rejected():
    with pytest.raises(TypeError, match="already has a handler"):
        class Again(TaskHandler):  # noqa: F841
            robot = "ugv"
            task = "goPosition"

            def run(self):
                return {}


def test_a_fault_in_the_detector_fails_the_task_and_halts(library):
    class Broken:
        def detect(self, image):
            raise RuntimeError("model file unreadable")

    fake = FakeTeam(FakeWorld(landmarks={5: (6.0, 6.0)}))
    d = Dispatcher(fake.team(), library, LandmarkLibrary(), detector=Broken(),
                   pixel_to_floor=fake_pixel_to_floor)
    try:
        results = d.execute(Plan((Task("uav", "searchNum", {"number": 5}),
                                  Task("ugv", "goToUavLoc", {}))))
    finally:
        d.close()
    assert len(results) == 1 and results[0].status is TaskStatus.FAILED
    assert "model file unreadable" in results[0].reason
