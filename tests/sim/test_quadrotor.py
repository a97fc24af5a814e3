"""Quadrotor: arming rules, takeoff, setpoint holding, limits, landing."""

import math

import pytest

from multibot.domain.errors import SafetyError
from multibot.robots.interface import FlightMode
from multibot.sim.drivers import sim_team
from multibot.sim.simulator import Simulator
from multibot.sim.world import RobotStart, WorldSpec

WORLD = WorldSpec(20.0, (), (), (RobotStart("uav", 0.0, 0.0), RobotStart("ugv", -8.0, -8.0)))


@pytest.fixture
def sim():
    return Simulator(WORLD, seed=3)


def test_takeoff_needs_arming_and_disarm_needs_the_ground(sim):
    uav = sim_team(sim).uav
    with pytest.raises(SafetyError, match="disarmed"):
        uav.takeoff(3.0)
    with pytest.raises(SafetyError):
        uav.set_position(1.0, 1.0, 2.0)
    uav.arm()
    uav.takeoff(3.0)
    assert uav.status().mode is FlightMode.TAKING_OFF
    sim_team(sim).clock.sleep(6.0)
    assert uav.status().mode is FlightMode.FLYING
    with pytest.raises(SafetyError, match="in the air"):
        uav.disarm()
    with pytest.raises(SafetyError, match="finite"):
        uav.set_position(float("nan"), 0.0, 3.0)


def test_holds_a_position_setpoint_within_a_few_cm(sim):
    team = sim_team(sim)
    team.uav.arm()
    team.uav.takeoff(3.0)
    team.clock.sleep(5.0)
    team.uav.set_position(4.0, -3.0, 5.0, yaw=1.0)
    team.clock.sleep(12.0)
    worst = 0.0
    for _ in range(40):  # 2 s of hovering
        team.clock.sleep(0.05)
        p = sim.truth()["uav"]
        worst = max(worst, math.dist((p.x, p.y, p.z), (4.0, -3.0, 5.0)))
    assert worst < 0.05
    assert sim.truth()["uav"].yaw == pytest.approx(1.0, abs=0.02)


def test_speed_and_tilt_limits(sim):
    team = sim_team(sim)
    team.uav.arm()
    team.uav.takeoff(4.0)
    team.clock.sleep(5.0)
    team.uav.set_position(9.0, 9.0, 4.0)
    top_speed = top_tilt = 0.0
    for _ in range(200):
        team.clock.sleep(0.05)
        q = sim.quad
        top_speed = max(top_speed, math.hypot(q.vel[0], q.vel[1]))
        top_tilt = max(top_tilt, math.acos(math.cos(q.att[0]) * math.cos(q.att[1])))
    assert 3.5 < top_speed <= 4.0 * 1.03
    assert top_tilt <= math.radians(35.0) * 1.1


def test_velocity_setpoint_and_climb_limit(sim):
    team = sim_team(sim)
    team.uav.arm()
    team.uav.takeoff(2.0)
    team.clock.sleep(4.0)
    team.uav.set_velocity(1.0, -0.5, 5.0)  # climb clamped to 2 m/s
    team.clock.sleep(3.0)
    odo = team.uav.odometry()
    assert odo.twist.vx == pytest.approx(1.0, abs=0.1)
    assert odo.twist.vy == pytest.approx(-0.5, abs=0.1)
    assert odo.twist.vz == pytest.approx(2.0, abs=0.15)


def test_land_touches_down_and_disarms(sim):
    team = sim_team(sim)
    team.uav.arm()
    team.uav.takeoff(3.0)
    team.clock.sleep(5.0)
    team.uav.land()
    assert team.uav.status().mode is FlightMode.LANDING
    team.clock.sleep(8.0)
    status = team.uav.status()
    assert status.mode is FlightMode.LANDED and not status.armed
    assert sim.truth()["uav"].z == 0.0
    assert [e.kind for e in sim.events] == ["armed", "takeoff", "landed"]


def test_estimate_and_imu_are_close_to_truth(sim):
    team = sim_team(sim)
    team.uav.arm()
    team.uav.takeoff(3.0)
    team.clock.sleep(6.0)
    odo, truth = team.uav.odometry(), sim.truth()["uav"]
    assert math.dist((odo.pose.x, odo.pose.y), (truth.x, truth.y)) < 0.15
    assert odo.stamp <= team.clock.now()
    imu = team.uav.imu()
    assert imu.linear_acceleration[2] == pytest.approx(9.81, abs=0.3)  # hovering: 1 g up
    assert max(abs(w) for w in imu.angular_velocity) < 0.05


def test_holds_its_setpoint_in_wind_and_gusts():
    from multibot.sim.simulator import SimConfig

    sim = Simulator(WORLD, seed=3, config=SimConfig(wind=(3.0, -1.0), gust=0.5))
    team = sim_team(sim)
    team.uav.arm()
    team.uav.takeoff(4.0)
    team.clock.sleep(15.0)
    errors = []
    for _ in range(100):  # 5 s
        team.clock.sleep(0.05)
        p = sim.truth()["uav"]
        errors.append(math.dist((p.x, p.y, p.z), (0.0, 0.0, 4.0)))
    assert max(errors) < 0.15  # gusts push it a few cm; the velocity integrator holds it
    assert abs(sim.quad.att[1]) > 0.005 or abs(sim.quad.att[0]) > 0.005  # leaning into it


def test_a_landed_uav_is_not_blown_away():
    from multibot.sim.simulator import SimConfig

    sim = Simulator(WORLD, seed=3, config=SimConfig(wind=(8.0, 0.0)))
    sim_team(sim).clock.sleep(5.0)
    pose = sim.truth()["uav"]
    assert (pose.x, pose.y, pose.z) == (0.0, 0.0, 0.0)


def test_velocity_control_during_takeoff_ends_flying(sim):
    team = sim_team(sim)
    team.uav.arm()
    team.uav.takeoff(5.0)
    team.clock.sleep(0.5)
    team.uav.set_velocity(0.5, 0.0, 1.0)
    team.clock.sleep(3.0)
    assert team.uav.status().mode is FlightMode.FLYING
    team.uav.hold()
    team.clock.sleep(3.0)
    assert team.uav.status().mode is FlightMode.FLYING
    assert math.hypot(*sim.quad.vel) < 0.1  # braked


def test_hold_on_the_ground_stays_landed(sim):
    team = sim_team(sim)
    team.uav.arm()
    team.uav.hold()
    team.clock.sleep(1.0)
    status = team.uav.status()
    assert status.mode is FlightMode.LANDED and status.armed
    assert sim.truth()["uav"].z == 0.0
