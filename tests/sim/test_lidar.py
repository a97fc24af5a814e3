"""LiDAR geometry: beams toward known walls and boxes return their distances."""

import math

import numpy as np
import pytest

from multibot.sim.drivers import sim_team
from multibot.sim.lidar import Lidar, LidarParams
from multibot.sim.simulator import Simulator
from multibot.sim.world import Box, RobotStart, WorldSpec

EMPTY = WorldSpec(20.0, (), ())


def _beam(lidar, angle):
    """Index of the beam pointing at body angle ``angle``."""
    return int(round((angle - lidar.angle_min) / lidar.angle_increment)) % lidar.p.beams


def test_beam_toward_a_wall_returns_its_distance():
    lidar = Lidar(EMPTY)
    r = lidar.true_ranges(2.0, 1.0, 0.0)
    assert r[_beam(lidar, 0.0)] == pytest.approx(8.0)  # east wall at x = 10
    assert r[_beam(lidar, math.pi / 2)] == pytest.approx(9.0)  # north wall
    assert np.isinf(r[_beam(lidar, math.pi)])  # west wall 12 m away: beyond range
    diag = r[_beam(lidar, math.pi / 4)]
    assert diag == pytest.approx(8.0 * math.sqrt(2))  if diag < 10 else np.isinf(diag)


def test_beams_are_in_the_body_frame():
    lidar = Lidar(EMPTY)
    r = lidar.true_ranges(2.0, 1.0, math.pi / 2)  # facing north
    assert r[_beam(lidar, 0.0)] == pytest.approx(9.0)
    assert r[_beam(lidar, -math.pi / 2)] == pytest.approx(8.0)  # east is to the right


def test_beam_toward_a_rotated_box():
    box = Box(5.0, 0.0, 1.0, 1.0, math.pi / 4)  # a diamond: its corner points at the sensor
    lidar = Lidar(WorldSpec(20.0, (box,), ()))
    r = lidar.true_ranges(0.0, 0.0, 0.0)
    assert r[_beam(lidar, 0.0)] == pytest.approx(5.0 - math.sqrt(0.5))
    low = Lidar(WorldSpec(20.0, (Box(5.0, 0.0, 1.0, 1.0, 0.0, 0.2),), ()))  # under the plane
    assert low.true_ranges(0.0, 0.0, 0.0)[_beam(low, 0.0)] == pytest.approx(10.0)


def test_noise_is_small_seeded_and_float32():
    lidar = Lidar(EMPTY, LidarParams(noise=0.01))
    a = lidar.scan(2.0, 1.0, 0.0, np.random.default_rng(1))
    b = lidar.scan(2.0, 1.0, 0.0, np.random.default_rng(1))
    truth = lidar.true_ranges(2.0, 1.0, 0.0)
    assert a.dtype == np.float32 and a.tobytes() == b.tobytes()
    hit = np.isfinite(truth)
    assert np.abs(a[hit] - truth[hit]).max() < 0.06
    assert np.abs(a[hit] - truth[hit]).mean() > 0.002


def test_scan_through_the_seam():
    world = WorldSpec(20.0, (Box(3.0, 0.0, 1.0, 2.0),), (),
                      (RobotStart("uav", 0.0, -3.0), RobotStart("ugv", 0.0, 0.0)))
    sim = Simulator(world, seed=2)
    scan = sim_team(sim).ugv.scan()
    assert scan is not None and len(scan.ranges) == 360
    i = int(round((0.0 - scan.angle_min) / scan.angle_increment))
    assert scan.ranges[i] == pytest.approx(2.5, abs=0.05)
    assert scan.range_max == 10.0
