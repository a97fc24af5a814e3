"""Grid SLAM front end for the UGV: odometry + LiDAR -> pose estimate + occupancy grid.

The role Gmapping plays in the paper (Grisetti et al., IEEE T-RO 2007), with a single
hypothesis instead of a particle filter: between scans the pose is predicted from the wheel
odometry's increments; at each scan (rate-limited, and only once the robot has moved, as Gmapping's
``linearUpdate``/``angularUpdate``) the prediction is corrected by correlative scan matching
against the map built so far, and the scan is then folded into the map at the corrected pose.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from multibot.domain.angles import wrap_angle
from multibot.robots.interface import LaserScan, Odometry, Pose
from multibot.robots.mapping.grid import GridGeometry, OccupancyGrid, SensorModel, scan_points
from multibot.robots.mapping.scan_match import LikelihoodField, MatchConfig, match


def compose(a: Pose, dx: float, dy: float, dyaw: float) -> Pose:
    """``a`` moved by a body-frame increment (dx, dy [m], dyaw [rad])."""
    c, s = math.cos(a.yaw), math.sin(a.yaw)
    return Pose(a.x + c * dx - s * dy, a.y + s * dx + c * dy, a.z, a.roll, a.pitch,
                wrap_angle(a.yaw + dyaw))


def relative(a: Pose, b: Pose) -> tuple[float, float, float]:
    """Body-frame increment from ``a`` to ``b``: ``compose(a, *relative(a, b)) == b``."""
    c, s = math.cos(a.yaw), math.sin(a.yaw)
    dx, dy = b.x - a.x, b.y - a.y
    return (c * dx + s * dy, -s * dx + c * dy, wrap_angle(b.yaw - a.yaw))


@dataclass(frozen=True)
class SlamConfig:
    resolution: float = 0.1  # [m]
    half_extent: float = 10.5  # [m] the grid covers [-h, h]^2 (``for_arena`` sets it)
    border: float = 0.5  # [m] map beyond the walls (``for_arena``)
    scan_period: float = 0.2  # [s] at most this often (5 Hz)
    field_period: float = 0.4  # [s] the matcher's field is rebuilt from the map this often
    linear_update: float = 0.05  # [m] travel before a new scan is used
    angular_update: float = 0.05  # [rad]
    match_points: int = 90  # scan end points used for matching
    map_beams: int | None = None  # beams used for mapping (None: all)

    def for_arena(self, half: float) -> SlamConfig:
        """This configuration with the grid sized for an arena whose walls are at |x|, |y| =
        ``half`` [m]: the arena and ``border`` beyond it (a 20 m arena: +-10.5 m)."""
        return replace(self, half_extent=half + self.border)


class GridSlam:
    """Pose tracking and mapping from a drifting odometry and a planar LiDAR."""

    def __init__(self, start: Odometry, config: SlamConfig | None = None,
                 sensor: SensorModel | None = None,
                 match_config: MatchConfig | None = None) -> None:
        self.config = config or SlamConfig()
        geo = GridGeometry.square(self.config.half_extent, self.config.resolution)
        self.grid = OccupancyGrid(geo, sensor)
        self.field = LikelihoodField(geo, (match_config or MatchConfig()).sigma)
        self.match_config = match_config or MatchConfig()
        self._odom_ref = start.pose  # odometry at the last correction
        self._pose_ref = start.pose  # corrected pose at the last correction
        self._last_scan_stamp = -math.inf
        self._field_stamp = -math.inf
        self._scans = 0
        self.matches = 0
        self.last_score = 0.0

    @property
    def scans(self) -> int:
        """Scans folded into the map."""
        return self._scans

    def pose(self, odom: Odometry) -> Pose:
        """Current pose estimate: the last correction plus the odometry's increment since."""
        return compose(self._pose_ref, *relative(self._odom_ref, odom.pose))

    def update(self, odom: Odometry, scan: LaserScan | None) -> Pose:
        """Use the newest scan if it is due; returns the pose estimate."""
        predicted = self.pose(odom)
        if scan is None or scan.stamp - self._last_scan_stamp < self.config.scan_period - 1e-9:
            return predicted
        if self._scans > 0:
            dx, dy, dyaw = relative(self._odom_ref, odom.pose)
            if math.hypot(dx, dy) < self.config.linear_update and \
                    abs(dyaw) < self.config.angular_update:
                return predicted
        self._last_scan_stamp = scan.stamp
        pose = predicted
        if self._scans > 0:
            if scan.stamp - self._field_stamp >= self.config.field_period - 1e-9:
                self.field.update(self.grid.occupied(), self.grid.version, self.grid.hit_means())
                self._field_stamp = scan.stamp
            angles, ranges = scan_points(scan, self.config.match_points)
            result = match(self.field, angles, ranges, predicted, self.match_config)
            self.last_score = result.score
            if result.accepted:
                pose = result.pose
                self.matches += 1
        self.grid.integrate(self._thin(scan), pose)
        self._scans += 1
        self._odom_ref, self._pose_ref = odom.pose, pose
        return pose

    def _thin(self, scan: LaserScan) -> LaserScan:
        n = self.config.map_beams
        if n is None or scan.ranges.size <= n:
            return scan
        step = int(math.ceil(scan.ranges.size / n))
        return LaserScan(scan.stamp, scan.angle_min, scan.angle_increment * step, scan.range_min,
                         scan.range_max, np.asarray(scan.ranges)[::step])
