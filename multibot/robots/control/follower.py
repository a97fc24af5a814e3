"""Path follower for the differential-drive UGV: a look-ahead ("carrot") point on the path
(pure pursuit, Coulter 1992), steered through the APF heading, with a trapezoidal speed profile
and a hard stop when the LiDAR sees something the robot's disc would sweep along its arc.

``step`` is a pure function of the pose estimate, the path and the scan; it returns the body
velocity to command, kept within the robot's speed and yaw-rate limits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from multibot.domain.angles import wrap_angle
from multibot.robots.interface import Pose
from multibot.robots.planning.apf import ApfConfig, apf_heading

Point = tuple[float, float]
STILL = 0.05  # [m/s] slower than this the robot counts as standing (it may turn on the spot)


@dataclass(frozen=True)
class FollowerConfig:
    lookahead: float = 0.6  # [m]
    speed_max: float = 1.5  # [m/s]
    yaw_rate_max: float = 2.0  # [rad/s]
    accel: float = 0.8  # [m/s^2] braking used for the speed profiles (the UGV brakes at 1.0)
    heading_gain: float = 3.0  # [1/s] yaw rate per rad of heading error
    turn_in_place: float = 0.9  # [rad] larger heading errors turn on the spot
    goal_tolerance: float = 0.22  # [m] (the tasks accept <= 0.3 m: no crawl to the last cm)
    hull_radius: float = 0.35  # [m] disc containing the robot (for APF and the stop zone)
    stop_distance: float = 0.1  # [m] free travel below which forward motion stops


@dataclass(frozen=True)
class Command:
    linear: float  # [m/s]
    angular: float  # [rad/s]
    done: bool = False  # the goal is reached
    blocked: bool = False  # stopped by the safety zone


class PathFollower:
    """Tracks one path; keeps the index of the segment it is on."""

    def __init__(self, path: list[Point], config: FollowerConfig | None = None,
                 apf: ApfConfig | None = None) -> None:
        if len(path) < 2:
            raise ValueError("a path needs at least two points")
        self.path: list[Point] = [(float(p[0]), float(p[1])) for p in path]
        self.config = config or FollowerConfig()
        self.apf = apf or ApfConfig()
        self.segment = 0
        self._seg_len = [math.dist(a, b) for a, b in zip(self.path, self.path[1:], strict=False)]

    @property
    def goal(self) -> Point:
        return self.path[-1]

    def remaining(self, pose: Pose) -> list[Point]:
        """The path still ahead: the robot's position, then the vertices not yet passed."""
        return [(pose.x, pose.y)] + list(self.path[self.segment + 1:])

    def _project(self, x: float, y: float) -> None:
        """Advance ``segment`` past the segments whose end the robot has passed."""
        while self.segment < len(self._seg_len) - 1:
            (ax, ay), (bx, by) = self.path[self.segment], self.path[self.segment + 1]
            L = self._seg_len[self.segment]
            t = ((x - ax) * (bx - ax) + (y - ay) * (by - ay)) / (L * L) if L > 1e-9 else 1.0
            if t < 1.0 and math.hypot(x - bx, y - by) > self.config.lookahead * 0.5:
                break
            self.segment += 1

    def _carrot(self, x: float, y: float) -> Point:
        """The point ``lookahead`` ahead of the robot's projection on the path."""
        (ax, ay), (bx, by) = self.path[self.segment], self.path[self.segment + 1]
        L = self._seg_len[self.segment]
        t = ((x - ax) * (bx - ax) + (y - ay) * (by - ay)) / (L * L) if L > 1e-9 else 1.0
        t = min(max(t, 0.0), 1.0)
        left = self.config.lookahead
        px, py = ax + t * (bx - ax), ay + t * (by - ay)
        seg, pos = self.segment, (px, py)
        while True:
            end = self.path[seg + 1]
            d = math.dist(pos, end)
            if d >= left or seg + 1 >= len(self.path) - 1:
                if d >= left:
                    k = left / d
                    return (pos[0] + k * (end[0] - pos[0]), pos[1] + k * (end[1] - pos[1]))
                return end
            left -= d
            seg, pos = seg + 1, end

    def distance_to_goal(self, x: float, y: float) -> float:
        """Path length [m] from the robot's position to the goal."""
        gx, gy = self.path[self.segment + 1]
        rest = sum(self._seg_len[self.segment + 1:])
        return math.hypot(gx - x, gy - y) + rest

    def step(self, pose: Pose, points_body: np.ndarray, speed: float = 0.0) -> Command:
        """Velocity command for this control step; ``points_body`` are LiDAR returns (n, 2) [m],
        ``speed`` the robot's present forward speed [m/s] (it cannot stop at once)."""
        cfg = self.config
        gx, gy = self.goal
        if math.hypot(gx - pose.x, gy - pose.y) < cfg.goal_tolerance:
            return Command(0.0, 0.0, done=True)
        self._project(pose.x, pose.y)
        cx, cy = self._carrot(pose.x, pose.y)
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        tx, ty = c * (cx - pose.x) + s * (cy - pose.y), -s * (cx - pose.x) + c * (cy - pose.y)
        heading, _push = apf_heading((tx, ty), points_body, cfg.hull_radius, self.apf)
        err = wrap_angle(heading)
        w_want = max(-cfg.yaw_rate_max, min(cfg.yaw_rate_max, cfg.heading_gain * err))
        remaining = self.distance_to_goal(pose.x, pose.y)
        v = min(cfg.speed_max, math.sqrt(2 * cfg.accel * max(remaining - 0.05, 0.0)) + 0.05)
        if abs(err) > cfg.turn_in_place:
            v = 0.0
        else:
            v *= math.cos(err) ** 2
        # the disc keeps rolling while it brakes: pick the sharpest turn whose swept arc stays
        # clear for the braking distance, then a speed that can still stop before the stop gap
        speed = max(speed, 0.0)
        braking = speed * speed / (2 * cfg.accel)
        ref = max(v, speed, 0.1)
        if v == 0.0 and speed < STILL:  # a disc turning on the spot sweeps nothing
            w, gap = w_want, arc_gap(points_body, 0.0, cfg.hull_radius)
        else:
            roomiest = (0.0, -math.inf)
            for w in (w_want, 0.5 * w_want, 0.0):
                gap = arc_gap(points_body, w / ref, cfg.hull_radius)
                if gap - cfg.stop_distance >= braking:
                    break
                roomiest = max(roomiest, (w, gap), key=lambda o: o[1])
            else:  # none clear: the turn that keeps the most room
                w, gap = roomiest
        v = min(v, math.sqrt(2 * cfg.accel * max(gap - cfg.stop_distance, 0.0)))
        blocked = gap <= cfg.stop_distance and abs(err) <= cfg.turn_in_place
        return Command(max(0.0, v), w, blocked=blocked)


def arc_gap(points: np.ndarray, curvature: float, hull: float, horizon: float = 2.0,
            step: float = 0.05) -> float:
    """Free travel [m] along the arc of ``curvature`` [1/m] before the robot's disc of radius
    ``hull`` [m] would touch one of the LiDAR ``points`` (n, 2) [m] (body frame); inf if none
    within ``horizon``. The disc sweeps the arc, so obstacles beside a turn count too."""
    if points.size == 0:
        return math.inf
    near = np.hypot(points[:, 0], points[:, 1]) < horizon + hull
    pts = points[near]
    if pts.size == 0:
        return math.inf
    s = np.arange(0.0, horizon + 1e-9, step)
    if abs(curvature) < 1e-6:
        px, py = s, np.zeros_like(s)
    else:
        px, py = np.sin(curvature * s) / curvature, (1 - np.cos(curvature * s)) / curvature
    d2 = (pts[None, :, 0] - px[:, None]) ** 2 + (pts[None, :, 1] - py[:, None]) ** 2
    hit = np.flatnonzero(d2.min(axis=1) < hull * hull)
    if hit.size == 0:
        return math.inf
    return float(max(s[hit[0]] - step, 0.0))
