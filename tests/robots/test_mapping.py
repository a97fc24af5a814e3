"""Occupancy grid, correlative scan matching and grid SLAM on the kinematic test double."""

import math

import numpy as np

from multibot.robots.interface import LaserScan, Odometry, Pose, Twist
from multibot.robots.mapping.grid import GridGeometry, OccupancyGrid, scan_points
from multibot.robots.mapping.scan_match import LikelihoodField, match
from multibot.robots.mapping.slam import GridSlam, compose, relative
from tests.robots.fakes import FakeTeam, FakeWorld

WORLD = FakeWorld(boxes=[(-3.0, -6.0, -1.0, 4.0), (2.0, -2.0, 4.0, 8.0), (-7.0, 3.0, -5.0, 5.0)])


def scan_at(x, y, yaw, world=WORLD):
    ang = -math.pi + np.arange(360) * (2 * math.pi / 360)
    return LaserScan(0.0, -math.pi, 2 * math.pi / 360, 0.1, 12.0,
                     world.raycast(x, y, ang + yaw, 12.0))


def test_scan_marks_the_wall_occupied_and_the_space_before_it_free():
    grid = OccupancyGrid(GridGeometry.square(10.5, 0.1))
    for _ in range(3):
        grid.integrate(scan_at(-8.0, -8.0, 0.3), Pose(-8.0, -8.0, yaw=0.3))
    occ = grid.occupied()
    r, c = grid.geometry.to_cell(-3.02, -5.0)  # the near face of the first box
    assert occ[r - 1:r + 2, c - 1:c + 2].any()
    r, c = grid.geometry.to_cell(-5.0, -5.0)  # open floor between robot and box
    assert grid.logodds[r, c] < grid.model.free_threshold
    r, c = grid.geometry.to_cell(-2.0, 0.0)  # inside the box: never seen
    assert grid.logodds[r, c] == 0.0


def test_pose_algebra_round_trips():
    a, b = Pose(1.0, -2.0, yaw=0.7), Pose(-0.5, 3.0, yaw=-2.9)
    c = compose(a, *relative(a, b))
    assert math.isclose(c.x, b.x, abs_tol=1e-9) and math.isclose(c.y, b.y, abs_tol=1e-9)
    assert math.isclose(math.cos(c.yaw - b.yaw), 1.0, abs_tol=1e-9)


def test_matching_recovers_a_known_pose_offset():
    grid = OccupancyGrid(GridGeometry.square(10.5, 0.1))
    for x, y in ((-8.0, -8.0), (-6.0, -7.0), (0.0, -8.0)):
        grid.integrate(scan_at(x, y, 0.0), Pose(x, y))
    field = LikelihoodField(grid.geometry, 0.12)
    field.update(grid.occupied(), grid.version, grid.hit_means())
    true = Pose(-5.5, -7.2, yaw=0.2)
    a, r = scan_points(scan_at(true.x, true.y, true.yaw), 90)
    guess = Pose(true.x + 0.11, true.y - 0.08, yaw=true.yaw + 0.035)
    result = match(field, a, r, guess)
    assert result.accepted
    assert math.hypot(result.pose.x - true.x, result.pose.y - true.y) < 0.04
    assert abs(result.pose.yaw - true.yaw) < 0.012


def test_slam_corrects_odometry_drift_while_driving():
    team = FakeTeam(WORLD, ugv_start=(-8.0, -8.0, 0.0))
    ugv = team.ugv
    ugv.drift = (1.05, 0.03)
    slam = GridSlam(ugv.odometry())
    for step in range(400):  # drive a loop: east, then north
        ugv.cmd_vel(1.0, 0.0 if step < 150 or step > 200 else 1.57 / 2.5)
        team.clock.sleep(0.05)
        pose = slam.update(ugv.odometry(), ugv.scan())
        if ugv.touching:
            break
    odom_err = math.hypot(ugv.ox - ugv.x, ugv.oy - ugv.y)
    est_err = math.hypot(pose.x - ugv.x, pose.y - ugv.y)
    assert odom_err > 0.5
    assert est_err < 0.15
    assert slam.matches > 50


def test_slam_without_motion_integrates_only_the_first_scan():
    team = FakeTeam(WORLD)
    slam = GridSlam(team.ugv.odometry())
    for _ in range(20):
        team.clock.sleep(0.05)
        slam.update(team.ugv.odometry(), team.ugv.scan())
    assert slam.scans == 1


def test_odometry_pose_is_used_between_scans():
    slam = GridSlam(Odometry(0.0, Pose(1.0, 1.0), Twist()))
    pose = slam.update(Odometry(0.1, Pose(1.5, 1.0, yaw=0.1), Twist()), None)
    assert math.isclose(pose.x, 1.5) and math.isclose(pose.yaw, 0.1)
