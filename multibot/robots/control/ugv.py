"""UGV navigation: SLAM (its own map and pose), Theta* global path, APF-steered path following,
replanning when the map shows something new (Theta*-APF, paper §2.2.2 and ref. 22).

The navigator never sees the simulator's ground truth: its pose is the wheel odometry corrected by
scan matching (:mod:`multibot.robots.mapping.slam`) and its obstacles are the LiDAR-built grid.
``start(goal)`` plans; each ``step()`` (after the layer's sensor update) returns the navigation
state and sends one velocity command.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from multibot.robots.control.follower import FollowerConfig, PathFollower
from multibot.robots.control.limits import SafetyLimits
from multibot.robots.control.state import NavState
from multibot.robots.interface import Pose, UgvDriver
from multibot.robots.mapping.grid import scan_points
from multibot.robots.mapping.slam import GridSlam, SlamConfig
from multibot.robots.planning.costmap import Costmap, PlannerConfig, PlanResult, plan_path
from multibot.robots.planning.theta_star import line_of_sight

Point = tuple[float, float]


@dataclass(frozen=True)
class UgvConfig:
    planner: PlannerConfig = field(default_factory=PlannerConfig)
    follower: FollowerConfig = field(default_factory=FollowerConfig)
    slam: SlamConfig = field(default_factory=SlamConfig)
    arena_half: float = 10.0  # [m] walls: everything beyond is an obstacle for the planner
    check_period: float = 0.5  # [s] how often the path is re-checked against the map
    blocked_patience: float = 1.0  # [s] stopped by the safety zone this long: replan
    stall_time: float = 6.0  # [s] no progress for this long: replan
    max_replans: int = 25


class UgvNavigator:
    """Pose estimate, map and goal-seeking for one differential-drive UGV."""

    def __init__(self, driver: UgvDriver, config: UgvConfig | None = None,
                 limits: SafetyLimits | None = None) -> None:
        self.driver = driver
        self.config = config or UgvConfig()
        self.limits = limits
        self.slam = GridSlam(driver.odometry(), self.config.slam)
        geo = self.slam.grid.geometry
        cx = geo.x0 + (np.arange(geo.nx) + 0.5) * geo.resolution
        cy = geo.y0 + (np.arange(geo.ny) + 0.5) * geo.resolution
        h = self.config.arena_half
        self._outside = (np.abs(cy)[:, None] > h) | (np.abs(cx)[None, :] > h)
        self.pose: Pose = self.slam.pose(driver.odometry())
        self.points_body = np.zeros((0, 2))
        self._idle_pose: Pose | None = None
        self.speed = 0.0  # [m/s] forward speed from the wheel odometry
        self.path: list[Point] | None = None
        self.goal: Point | None = None
        self.target: Point | None = None  # the goal planned to (moved off an obstacle's berth)
        self.replans = 0
        self.reason = ""
        self._costmap: Costmap | None = None
        self._costmap_version = -1
        self._follower: PathFollower | None = None
        self._next_check = 0.0
        self._blocked_since: float | None = None
        self._best_remaining = math.inf
        self._progress_at = 0.0

    # ------------------------------------------------------------------ sensing
    def update(self) -> Pose:
        """Read odometry and LiDAR, update the map and the pose estimate."""
        odom = self.driver.odometry()
        self.speed = odom.twist.vx
        idle = self._follower is None and self.slam.scans > 0 and odom.pose == self._idle_pose
        self._idle_pose = odom.pose
        if idle:  # standing still, nothing to follow: no new scan is needed
            self.pose = self.slam.pose(odom)
            return self.pose
        scan = self.driver.scan()
        self.pose = self.slam.update(odom, scan)
        if scan is not None:
            a, r = scan_points(scan)
            self.points_body = np.column_stack((np.cos(a) * r, np.sin(a) * r))
        return self.pose

    def costmap(self) -> Costmap:
        """The inflation source: mapped obstacles plus everything outside the walls."""
        grid = self.slam.grid
        if self._costmap is None or self._costmap_version != grid.version:
            self._costmap = Costmap(grid.geometry, grid.occupied() | self._outside)
            self._costmap_version = grid.version
        return self._costmap

    def occupancy(self) -> tuple[np.ndarray, tuple[float, float], float]:
        """The map for display: probability grid ``[row=y, col=x]``, its origin (x0, y0) [m]
        and resolution [m]."""
        g = self.slam.grid.geometry
        return self.slam.grid.probability(), (g.x0, g.y0), g.resolution

    # ------------------------------------------------------------------ goals
    def goal_blocked(self, goal: Point) -> str | None:
        """Why ``goal`` cannot be a UGV goal on the current map, or None."""
        cm = self.costmap()
        r, c = cm.geometry.to_cell(*goal)
        if not cm.geometry.inside(r, c) or self._outside[r, c]:
            return f"({goal[0]:.2f}, {goal[1]:.2f}) is outside the arena"
        if cm.distance[r, c] < self.config.planner.robot_radius * 0.5:
            return f"({goal[0]:.2f}, {goal[1]:.2f}) is inside an obstacle"
        return None

    def behind_surface(self, a: Point, b: Point) -> bool:
        """Whether a mapped surface lies between points ``a`` and ``b`` (e.g. the goal is inside
        the box whose face the robot stopped at)."""
        grid = self.slam.grid
        geo = grid.geometry
        ca, cb = geo.to_cell(*a), geo.to_cell(*b)
        if not (geo.inside(*ca) and geo.inside(*cb)):
            return True
        occ = grid.occupied().ravel().tolist()
        return not line_of_sight(occ, geo.nx, ca, cb)

    def enclosed(self, goal: Point) -> bool:
        """Whether the mapped obstacles wall ``goal`` off from the robot entirely (the goal is
        inside a box, say), whatever the robot's size."""
        from scipy import ndimage

        cm = self.costmap()
        geo = cm.geometry
        labels, _ = ndimage.label(~cm.obstacles)
        g, r = geo.to_cell(*goal), geo.to_cell(self.pose.x, self.pose.y)
        if not (geo.inside(*g) and geo.inside(*r)):
            return True
        return labels[g] == 0 or labels[g] != labels[r]

    def start(self, goal: Point) -> PlanResult:
        """Plan from the current pose estimate to ``goal``; the path is kept for following."""
        self.goal = goal
        self.replans = 0
        self._best_remaining = math.inf
        self._blocked_since = None
        return self._plan()

    def _plan(self) -> PlanResult:
        assert self.goal is not None
        result = plan_path(self.costmap(), (self.pose.x, self.pose.y), self.goal,
                           self.config.planner)
        if result.path is None:
            self.path, self._follower = None, None
            self.reason = result.reason
        else:
            self.path = result.path
            self.target = result.goal or self.goal
            self._follower = PathFollower(result.path, self.config.follower)
        return result

    def _path_still_free(self) -> bool:
        cm = self.costmap()
        geo = cm.geometry
        blocked = cm.blocked(self.config.planner.robot_radius)
        assert self._follower is not None
        pts = self._follower.remaining(self.pose)
        cells = [geo.to_cell(*p) for p in pts]
        if blocked[cells[0]]:  # the robot is close to something: judge from the next vertex
            cells = cells[1:]
        flat = blocked.ravel().tolist()
        for a, b in zip(cells, cells[1:], strict=False):
            if not (geo.inside(*a) and geo.inside(*b)) or \
                    not line_of_sight(flat, geo.nx, a, b):
                return False
        return True

    def _replan(self, now: float, why: str) -> NavState:
        self.replans += 1
        if self.replans > self.config.max_replans:
            self.reason = f"gave up after {self.config.max_replans} replans ({why})"
            return NavState.FAILED
        result = self._plan()
        if result.path is None:
            return NavState.FAILED
        self._blocked_since = None
        self._best_remaining = math.inf
        self._progress_at = now
        return NavState.RUNNING

    def step(self, now: float) -> NavState:
        """One control step at time ``now`` [s]: check the path, send a velocity command."""
        if self._follower is None:
            self.driver.stop()
            return NavState.FAILED
        cfg = self.config
        if now >= self._next_check:
            self._next_check = now + cfg.check_period
            if self.slam.grid.version != self._costmap_version and not self._path_still_free():
                if self._replan(now, "the map changed") is NavState.FAILED:
                    self.driver.stop()
                    return NavState.FAILED
        cmd = self._follower.step(self.pose, self.points_body, self.speed)
        if cmd.done:
            self.driver.stop()
            return NavState.ARRIVED
        remaining = self._follower.distance_to_goal(self.pose.x, self.pose.y)
        if remaining < self._best_remaining - 0.2:
            self._best_remaining, self._progress_at = remaining, now
        elif now - self._progress_at > cfg.stall_time:
            if self._replan(now, "no progress") is NavState.FAILED:
                self.driver.stop()
                return NavState.FAILED
        if cmd.blocked:
            self._blocked_since = now if self._blocked_since is None else self._blocked_since
            if now - self._blocked_since > cfg.blocked_patience:
                if self._replan(now, "the way ahead is blocked") is NavState.FAILED:
                    self.driver.stop()
                    return NavState.FAILED
        else:
            self._blocked_since = None
        f = cfg.follower
        linear = max(-f.speed_max, min(f.speed_max, cmd.linear))
        if self.limits is not None:  # the predictive fence, on the pose estimate
            linear = self.limits.fence_ugv(self.pose.x, self.pose.y, self.pose.yaw, linear,
                                           measured=self.speed)
        self.driver.cmd_vel(linear, max(-f.yaw_rate_max, min(f.yaw_rate_max, cmd.angular)))
        return NavState.RUNNING

    def halt(self) -> None:
        self._follower = None
        self.driver.stop()
