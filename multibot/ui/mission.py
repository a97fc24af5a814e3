"""One typed command's life in a session: what became of it, its progress, its summary.

A command is answered at once (``Submission``: accepted, queued, refused, or an override that
stopped the robots), then lives as a ``Job``: planning, then each task of its plan in turn. The
job follows the dispatcher's events to tell the operator which task runs and how far it got: the
share of the search route's waypoints the UAV has passed (``searchNum``), or of the distance to
its goal the UGV has covered (``goPosition``, ``goToUavLoc``, ``goToNum``), from the robot
layer's typed progress events (multibot/robots/events.py) where it sends them, else from the
robots' estimated poses.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Literal

from multibot.domain.fleet import robot_type
from multibot.domain.tasks import Plan, Task
from multibot.robots.events import (
    GoalProgress,
    MissionEvent,
    PathPlanned,
    SearchRoute,
    TaskStarted,
    WaypointProgress,
)

ROUTE_REACHED = 1.0  # [m] a search waypoint counts as passed this close
NEW_GOAL = 0.5  # [m] a path ending this far from the last goal is a new goal, not a re-plan
STOP_TEXT = {"stop": "robots braking", "hold": "robots braking to hold position",
             "land": "the UAV lands, the UGV brakes"}
@dataclass(frozen=True)
class Submission:
    """What became of a typed command, at once (the plan itself comes through the log)."""

    status: Literal["accepted", "queued", "refused", "stopped"]
    command: str
    reason: str = ""
    position: int = 0  # 1 = runs next

    def to_dict(self) -> dict[str, Any]:
        return {"status": self.status, "command": self.command, "reason": self.reason,
                "position": self.position}


@dataclass
class Job:
    """A command being planned or executed."""

    command: str
    source: str
    cancelled: bool = False
    plan: Plan | None = None
    index: int = 0  # 1-based task running now, 0 while planning
    code: Task | None = None  # the task running now
    task: str = ""  # the same, as the operator reads it: uav.searchNum(number=3)
    searching: bool = False
    progress: float | None = None  # 0..1, None where unknown
    route: list[list[float]] | None = None  # the UAV's search waypoints [m]
    route_next: int = 0
    goal: tuple[float, float, float] | None = None  # UGV goal x, y [m] and start distance [m]
    noted: bool = False  # the operator was told that planning takes a while
    started: float = field(default_factory=time.monotonic)

    def on_event(self, event: MissionEvent, ugv: dict[str, Any]) -> None:
        """Follow a dispatcher event: a task starts, a search route, a UGV path. ``ugv``: the
        UGV as the robot layer sees it (``x``, ``y`` [m])."""
        if isinstance(event, TaskStarted):
            self.index += 1
            self.code, self.task = event.code, str(event.code)
            self.searching = event.code.task == "searchNum"
            self.progress, self.route, self.route_next, self.goal = None, None, 0, None
        elif isinstance(event, SearchRoute):
            self.route = [[x, y] for x, y in event.waypoints]
            self.route_next, self.progress = 0, 0.0
        elif isinstance(event, WaypointProgress):
            self.route_next = max(self.route_next, event.waypoint)
            self.progress = max(self.progress or 0.0, self.route_next / max(1, event.waypoints))
        elif isinstance(event, GoalProgress):
            left = event.remaining  # [m] the robot layer's own estimate
            if self.goal is None:
                self.goal = (math.nan, math.nan, max(left, 1e-3))
            self.progress = max(self.progress or 0.0, min(1.0, 1.0 - left / self.goal[2]))
        elif isinstance(event, PathPlanned) and event.path:
            end = event.path[-1]
            if self.goal is None or not math.hypot(end[0] - self.goal[0],
                                                   end[1] - self.goal[1]) <= NEW_GOAL:
                dist = math.hypot(end[0] - ugv["x"], end[1] - ugv["y"])
                self.goal = (float(end[0]), float(end[1]), max(dist, 1e-3))
                self.progress = 0.0

    def track(self, robots: dict[str, dict[str, Any]]) -> None:
        """Update ``progress`` from the robots' poses."""
        if self.route and self.searching:
            uav = robots.get(self.code.robot if self.code else "uav") or _first(robots, "uav")
            while self.route_next < len(self.route) and math.hypot(
                    self.route[self.route_next][0] - uav["x"],
                    self.route[self.route_next][1] - uav["y"]) < ROUTE_REACHED:
                self.route_next += 1
            self.progress = self.route_next / len(self.route)
        elif self.goal is not None and not math.isnan(self.goal[0]):
            ugv = robots.get(self.code.robot if self.code else "ugv") or _first(robots, "ugv")
            left = math.hypot(self.goal[0] - ugv["x"], self.goal[1] - ugv["y"])
            self.progress = max(self.progress or 0.0, min(1.0, 1.0 - left / self.goal[2]))


def _first(robots: dict[str, dict[str, Any]], kind: str) -> dict[str, Any]:
    return next(v for k, v in robots.items() if robot_type(k) == kind)


def summary(plan: Plan, results: list[dict[str, Any]], took: float) -> tuple[bool, str]:
    """(success, the operator's closing line) for an executed plan; ``took`` [s] sim time."""
    ok = len(results) == len(plan.tasks) and all(r["success"] for r in results)
    found = [f"number {r['number']} at ({r['x']:.2f}, {r['y']:.2f})" for r in results
             if r.get("task") == "searchNum" and r["success"] and "x" in r]
    tail = f": found {', '.join(found)}" if found else ""
    if ok:
        return True, f"Mission complete in {took:.1f} s{tail}."
    failed = next((r for r in results if not r["success"]), None)
    why = failed["reason"] if failed else "nothing ran"
    return False, f"Mission not completed ({took:.1f} s): {why}{tail}."
