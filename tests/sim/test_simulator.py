"""The simulator behind the seam: determinism, time, thread-safe snapshots, sensor messages."""

import hashlib
import math
import threading

import numpy as np
import pytest

from multibot.robots.interface import (
    CameraImage,
    Clock,
    Imu,
    LaserScan,
    Odometry,
    RobotStatus,
    RobotTeam,
    UavDriver,
    UgvDriver,
)
from multibot.sim.drivers import sim_team
from multibot.sim.simulator import SimConfig, Simulator


def _mission(sim: Simulator, seconds: float = 8.0) -> str:
    """A scripted run; returns a hash of the trajectory and every sensor output."""
    team = sim_team(sim)
    h = hashlib.sha256()
    team.uav.arm()
    team.uav.takeoff(4.0)
    team.ugv.cmd_vel(0.8, 0.3)
    while team.clock.now() < seconds:
        if team.clock.now() > 4.0:
            team.uav.set_position(2.0, 1.0, 5.0)
        truth = sim.truth()
        for pose in truth.values():
            h.update(np.array([pose.x, pose.y, pose.z, pose.yaw]).tobytes())
        h.update(repr((team.uav.odometry(), team.ugv.odometry(), team.ugv.status())).encode())
        h.update(team.ugv.scan().ranges.tobytes())
        frame = team.uav.camera()
        h.update(frame.image[::8, ::8].tobytes())
        team.clock.sleep(0.1)
    return h.hexdigest()


def test_same_seed_same_trajectory_and_sensors_byte_for_byte():
    a = _mission(Simulator.from_seed(5, config=SimConfig(eager_sensors=True)))
    b = _mission(Simulator.from_seed(5))  # lazy sensors: the same bytes
    assert a == b
    assert _mission(Simulator.from_seed(6)) != a


def test_clock_advances_exactly_by_sleep():
    sim = Simulator.from_seed(0)
    clock = sim_team(sim).clock
    assert clock.now() == 0.0
    clock.sleep(0.05)
    clock.sleep(0.05)
    assert clock.now() == pytest.approx(0.1, abs=1e-12)
    clock.sleep(1.0)
    assert sim.step_count == round(1.1 / sim.config.dt)
    clock.sleep(0.0)
    clock.sleep(-1.0)
    assert clock.now() == pytest.approx(1.1)


def test_seam_conformance():
    """What any backend (sim, ROS, MAVLink) must hand the robot layer."""
    sim = Simulator.from_seed(2)
    team = sim_team(sim)
    assert isinstance(team, RobotTeam) and set(team.robots) == {"uav", "ugv"}
    assert isinstance(team.clock, Clock)
    assert isinstance(team.uav, UavDriver) and isinstance(team.ugv, UgvDriver)
    team.clock.sleep(0.2)
    assert isinstance(team.uav.odometry(), Odometry) and isinstance(team.ugv.odometry(), Odometry)
    assert isinstance(team.uav.imu(), Imu)
    scan = team.ugv.scan()
    assert isinstance(scan, LaserScan) and scan.ranges.dtype == np.float32
    for driver in (team.uav, team.ugv):
        assert isinstance(driver.status(), RobotStatus)
        frame = driver.camera()
        assert isinstance(frame, CameraImage) and frame.image.dtype == np.uint8
        assert frame.image.shape == (frame.info.height, frame.info.width, 3)
        assert frame.stamp <= team.clock.now()
        with pytest.raises(ValueError):
            frame.image[0, 0, 0] = 1  # shared frames are read-only


def test_camera_frame_carries_the_estimated_pose_at_its_tick():
    sim = Simulator.from_seed(3)
    team = sim_team(sim)
    team.uav.arm()
    team.uav.takeoff(5.0)
    team.clock.sleep(6.01)
    frame = team.uav.camera()
    assert team.clock.now() - frame.stamp < 1 / 30 + 1e-9
    truth = sim.truth()["uav"]
    assert math.dist((frame.pose.x, frame.pose.y, frame.pose.z),
                     (truth.x, truth.y, truth.z)) < 0.2
    assert frame.pose != truth  # the estimate, not ground truth
    assert team.uav.camera() is frame  # cached until the next frame is due


def test_snapshot_is_safe_while_another_thread_steps():
    sim = Simulator.from_seed(1)
    team = sim_team(sim)
    team.ugv.cmd_vel(1.0, 0.5)
    times, errors = [], []

    def reader():
        try:
            for _ in range(300):
                snap = sim.snapshot()
                times.append(snap["time"])
                assert set(snap["robots"]) == {"uav", "ugv"}
        except Exception as exc:  # noqa: BLE001 - collected and asserted below
            errors.append(exc)

    thread = threading.Thread(target=reader)
    thread.start()
    for _ in range(100):
        team.clock.sleep(0.05)
    thread.join()
    assert not errors
    assert times == sorted(times)


def test_background_real_time_mode_moves_the_world_and_sleep_waits():
    with Simulator.from_seed(1) as sim:
        team = sim_team(sim)
        team.ugv.cmd_vel(1.0, 0.0)
        sim.start(realtime_factor=50.0)
        team.clock.sleep(1.0)  # returns once the background thread has run 1 s of world
        assert team.clock.now() >= 1.0
        assert sim.snapshot()["running"]
    assert not sim.snapshot()["running"]
    assert sim.truth()["ugv"] != sim.world.start("ugv")


def test_paced_sleep_without_a_thread():
    sim = Simulator.from_seed(1, realtime_factor=100.0)
    sim_team(sim).clock.sleep(0.3)
    assert sim.time == pytest.approx(0.3, abs=sim.config.dt)


def test_bad_realtime_factor_and_seed_are_refused():
    with pytest.raises(ValueError):
        Simulator.from_seed(1, realtime_factor=0.0)
    with pytest.raises(ValueError):
        Simulator(Simulator.from_seed(1).world, seed=-3)


def test_downward_camera_sees_the_ugv_drive_under_a_hovering_uav():
    from multibot.sim.world import RobotStart, WorldSpec

    world = WorldSpec(20.0, (), (), (RobotStart("uav", 3.0, 0.0), RobotStart("ugv", -6.0, 0.0)))
    sim = Simulator(world, seed=1)
    team = sim_team(sim)
    team.uav.arm()
    team.uav.takeoff(4.0)
    team.clock.sleep(8.0)

    def green(frame):
        b, g, r = (frame.image[..., i].astype(int) for i in range(3))
        return int(((g > b + 60) & (g > r + 60)).sum())

    before = team.uav.camera()
    team.clock.sleep(0.5)
    again = team.uav.camera()
    assert again.stamp > before.stamp and green(before) == green(again) == 0
    assert not np.array_equal(before.image, again.image)  # fresh noise on every frame
    team.ugv.cmd_vel(1.5, 0.0)
    team.clock.sleep(6.0)  # 9 m at 1.5 m/s, after the ramp: close to x = 3
    team.ugv.stop()
    team.clock.sleep(1.0)
    assert abs(sim.truth()["ugv"].x - 3.0) < 1.0
    assert green(team.uav.camera()) > 500  # the UGV's top, seen from 4 m


_HASH_SCRIPT = """
import hashlib, sys
from multibot.sim.simulator import Simulator
from multibot.sim.drivers import sim_team
sim = Simulator.from_seed(8)
team = sim_team(sim)
team.uav.arm(); team.uav.takeoff(3.0); team.ugv.cmd_vel(1.0, 0.4)
h = hashlib.sha256(sim.world.to_json().encode())
for _ in range(40):
    team.clock.sleep(0.05)
    h.update(repr((sim.truth(), team.uav.odometry(), team.ugv.odometry())).encode())
    h.update(team.ugv.scan().ranges.tobytes())
h.update(team.uav.camera().image.tobytes())
print(h.hexdigest())
"""


def test_byte_identical_across_processes():
    import os
    import subprocess
    import sys

    env = {**os.environ, "PYTHONHASHSEED": "random"}
    runs = {subprocess.run([sys.executable, "-c", _HASH_SCRIPT], capture_output=True, text=True,
                           check=True, env=env, timeout=120).stdout for _ in range(2)}
    assert len(runs) == 1 and len(runs.pop().strip()) == 64


def test_a_fleet_has_a_driver_per_robot_and_each_ugv_sees_the_other_in_its_lidar():
    from multibot.sim.world import from_dict

    world = from_dict({"arena": {"size": 12},
                       "robots": {"uav1": {"x": -4, "y": -4}, "uav2": {"x": -2, "y": -4},
                                  "ugv1": {"x": 0.0, "y": 0.0}, "ugv2": {"x": 2.0, "y": 0.0}}})
    sim = Simulator(world, seed=1)
    team = sim_team(sim)
    assert list(team.robots) == ["uav1", "uav2", "ugv1", "ugv2"]
    assert set(sim.truth()) == set(team.robots) == set(sim.snapshot()["robots"])
    team.clock.sleep(0.2)
    scan = team.robots["ugv1"].scan()
    ahead = scan.ranges[len(scan.ranges) // 2]  # beam 180 of 360: straight ahead (+x)
    assert ahead == pytest.approx(2.0 - 0.35, abs=0.05)  # the other UGV's rear face
    lone = Simulator(from_dict({"arena": {"size": 12},
                                "robots": {"ugv": {"x": 0.0, "y": 0.0}}}), seed=1)
    lone.sleep(0.2)
    assert lone.produce("lidar")[1][len(scan.ranges) // 2] > 5.0  # only the wall


def test_a_ugv_driven_into_another_stops_and_counts_a_collision():
    from multibot.sim.world import from_dict

    world = from_dict({"arena": {"size": 12},
                       "robots": {"ugv1": {"x": 0.0, "y": 0.0}, "ugv2": {"x": 1.5, "y": 0.0}}})
    sim = Simulator(world, seed=1)
    team = sim_team(sim)
    team.robots["ugv1"].cmd_vel(1.0, 0.0)
    team.clock.sleep(3.0)
    a, b = sim.ugvs["ugv1"], sim.ugvs["ugv2"]
    assert math.hypot(a.x - b.x, a.y - b.y) >= 0.7 - 1e-6
    assert team.robots["ugv1"].status().collisions == 1 and sim.collisions == 1
