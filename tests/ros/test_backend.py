"""The ``ros2`` backend against the served simulator: the seam's conformance check, stop
latency, and faults (a bridge killed mid-task, commands while a robot is absent, reconnect)."""

from __future__ import annotations

import math
import signal
import threading
import time

import pytest

from tests.ros.conftest import SimServer, wait_for

pytest.importorskip("rclpy")
pytest.importorskip("pymavlink")
pytestmark = pytest.mark.netns


@pytest.fixture(scope="module")
def sim():
    server = SimServer(seed=5, rtf=4.0)
    yield server
    server.stop()


@pytest.fixture(scope="module")
def backend(sim):
    from multibot.ros.backend import Ros2Backend

    b = Ros2Backend()
    b.start()
    yield b
    b.close()


@pytest.fixture(scope="module")
def dispatcher(backend, library):
    from multibot.core.dispatch import Dispatcher
    from multibot.domain.landmarks import LandmarkLibrary
    from multibot.robots.layer import LayerConfig

    d = Dispatcher(backend.team, library, LandmarkLibrary(),
                   config=LayerConfig(sync_detection=False))
    yield d
    d.close()


def test_the_backend_passes_the_seams_conformance_check(backend):
    from multibot.sim.conformance import check_team

    assert backend.truth() is None
    check_team(backend.team)
    check_team(backend.team, active=True)


def _speed(backend) -> float:
    return backend.ugv.odometry().twist.vx


def test_stop_reaches_the_remote_ugv_within_0_2_s(backend):
    ugv = backend.ugv
    assert wait_for(lambda: (ugv.cmd_vel(0.6, 0.0), _speed(backend) > 0.5)[1], 5.0)
    before = _speed(backend)
    t0 = time.monotonic()
    ugv.stop()
    assert wait_for(lambda: _speed(backend) < before - 0.05, 1.0, period=0.002)
    assert time.monotonic() - t0 < 0.2
    assert wait_for(lambda: abs(_speed(backend)) < 0.02, 3.0)


def _run_plan(dispatcher, tasks):
    from multibot.domain.tasks import Plan, Task

    plan = Plan(tuple(Task(*t) for t in tasks))
    box: dict = {}
    thread = threading.Thread(target=lambda: box.setdefault("r", dispatcher.execute(plan)))
    thread.start()
    return thread, box


def test_ugv_bridge_killed_mid_task_fails_it_fast_refuses_commands_then_reconnects(
        sim, backend, dispatcher):
    from multibot.domain.errors import RobotLostError

    start = backend.ugv.odometry().pose
    goal = (-start.x * 0.5, -start.y * 0.5)
    thread, box = _run_plan(dispatcher, [("ugv", "goPosition", {"x": goal[0], "y": goal[1]})])
    assert wait_for(lambda: _speed(backend) > 0.2, 10.0), "the UGV never got going"
    t_kill = time.monotonic()
    sim.signal(signal.SIGUSR2)  # the UGV's bridge goes away
    thread.join(timeout=5.0)
    assert not thread.is_alive(), "the task hung"
    noticed = time.monotonic() - t_kill
    (result,) = box["r"]
    assert not result.success and "UGV lost" in result.reason
    assert noticed < 1.0, f"noticed after {noticed:.2f} s"
    with pytest.raises(RobotLostError, match="not connected"):
        backend.ugv.cmd_vel(0.2, 0.0)
    sim.signal(signal.SIGUSR2)  # back
    assert wait_for(backend.ugv.link.present, 5.0)
    before = backend.ugv.odometry().pose
    backend.ugv.cmd_vel(0.3, 0.0)
    backend.clock.sleep(1.0)
    backend.ugv.stop()
    after = backend.ugv.odometry().pose
    assert math.hypot(after.x - before.x, after.y - before.y) > 0.1


def test_uav_link_killed_while_the_ugv_drives_halts_the_ugv_and_refuses_uav_commands(
        sim, backend, dispatcher):
    from multibot.domain.errors import RobotLostError

    assert wait_for(lambda: backend.uav.link.present() and backend.ugv.link.present(), 5.0)
    start = backend.ugv.odometry().pose
    thread, box = _run_plan(dispatcher, [("ugv", "goPosition", {"x": -start.x * 0.5,
                                                                "y": -start.y * 0.5})])
    assert wait_for(lambda: _speed(backend) > 0.2, 10.0)
    t_kill = time.monotonic()
    sim.signal(signal.SIGUSR1)  # the MAVLink vehicle goes away
    thread.join(timeout=5.0)
    assert not thread.is_alive()
    noticed = time.monotonic() - t_kill
    (result,) = box["r"]
    assert not result.success and "UAV lost" in result.reason and noticed < 1.0
    assert wait_for(lambda: abs(_speed(backend)) < 0.02, 3.0), "the other robot was halted"
    with pytest.raises(RobotLostError, match="not connected"):
        backend.uav.set_position(0.0, 0.0, 3.0)
    sim.signal(signal.SIGUSR1)
    assert wait_for(backend.uav.link.present, 5.0)
    backend.uav.arm()
    assert backend.uav.status().armed
    backend.uav.disarm()
