"""UGV: acceleration limits, collisions with boxes and walls, drifting odometry."""

import math

import pytest

from multibot.sim.drivers import sim_team
from multibot.sim.simulator import Simulator
from multibot.sim.world import Box, RobotStart, WorldSpec


def _world(*boxes, x=0.0, y=0.0, yaw=0.0):
    return WorldSpec(20.0, tuple(boxes), (),
                     (RobotStart("uav", -5.0, -5.0), RobotStart("ugv", x, y, yaw)))


def test_driven_into_a_box_it_stops_and_reports_the_collision():
    sim = Simulator(_world(Box(3.0, 0.0, 1.0, 2.0)), seed=1)
    team = sim_team(sim)
    team.ugv.cmd_vel(1.0, 0.0)
    team.clock.sleep(8.0)
    status = team.ugv.status()
    assert status.collision and status.collisions == 1
    ugv = sim.truth()["ugv"]
    assert 2.5 - 0.35 - 0.05 < ugv.x <= 2.5 - 0.35  # stopped at the box face, not inside
    assert status.extra["speed"] == 0.0
    events = [e for e in sim.events_since(0) if e["kind"] == "collision"]
    assert len(events) == 1 and events[0]["robot"] == "ugv"
    team.clock.sleep(2.0)  # pushing on does not count again; backing off frees it
    assert team.ugv.status().collisions == 1
    team.ugv.cmd_vel(-0.5, 0.0)
    team.clock.sleep(2.0)
    assert not team.ugv.status().collision and sim.truth()["ugv"].x < ugv.x - 0.5


def test_wall_collision():
    sim = Simulator(_world(x=8.0, yaw=0.0), seed=1)
    team = sim_team(sim)
    team.ugv.cmd_vel(1.5, 0.0)
    team.clock.sleep(5.0)
    assert team.ugv.status().collisions == 1
    assert sim.truth()["ugv"].x == pytest.approx(10.0 - 0.35, abs=0.05)


def test_acceleration_and_speed_limits():
    sim = Simulator(_world(x=-8.0), seed=1)
    team = sim_team(sim)
    team.ugv.cmd_vel(5.0, 0.0)  # clamped to 1.5 m/s
    team.clock.sleep(0.5)
    assert sim.ugv.v == pytest.approx(0.5, abs=0.02)  # 1 m/s^2
    team.clock.sleep(3.0)
    assert sim.ugv.v == pytest.approx(1.5)
    team.ugv.stop()
    team.clock.sleep(0.5)
    assert sim.ugv.v == pytest.approx(1.0, abs=0.02)


def test_turning_in_place_and_arc():
    sim = Simulator(_world(), seed=1)
    team = sim_team(sim)
    team.ugv.cmd_vel(0.0, 1.0)
    team.clock.sleep(math.pi / 2)  # ramps of 1/3 s at 3 rad/s^2 up and down: angle = 1 * T
    team.ugv.stop()
    team.clock.sleep(1.0)
    pose = sim.truth()["ugv"]
    assert math.hypot(pose.x, pose.y) < 1e-9  # in place
    assert pose.yaw == pytest.approx(math.pi / 2, abs=0.01)


def test_odometry_starts_true_and_drifts_with_distance():
    sim = Simulator(_world(x=-8.0, y=-8.0), seed=4)
    team = sim_team(sim)
    odo = team.ugv.odometry()
    assert (odo.pose.x, odo.pose.y, odo.pose.yaw) == (-8.0, -8.0, 0.0)
    for _ in range(4):  # drive a square loop, 4 x 5 m
        team.ugv.cmd_vel(1.0, 0.0)
        team.clock.sleep(5.0)
        team.ugv.cmd_vel(0.0, 1.0)
        team.clock.sleep(1.4)
    team.ugv.stop()
    team.clock.sleep(1.0)
    truth, odo = sim.truth()["ugv"], team.ugv.odometry().pose
    err = math.hypot(truth.x - odo.x, truth.y - odo.y)
    assert 0.005 < err < 1.5  # drifts, but it is odometry, not noise
