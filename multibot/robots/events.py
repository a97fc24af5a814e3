"""Mission events: what the robot layer and the dispatcher tell an operator interface.

One frozen dataclass per kind, each with its typed payload, so that a consumer matches on the
type (``isinstance`` / ``match``) instead of picking keys out of a dict. Every event has
``message`` (an operator line of the paper's Table 1, or ``""``), the ``robot`` and ``task`` it
concerns where there is one, and ``data()``, its payload as JSON-able values (for logs).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any, ClassVar

from multibot.domain.landmarks import Landmark
from multibot.domain.tasks import Task, TaskResult

Point = tuple[float, float]


class EventKind(StrEnum):
    PLAN = "plan"  # a plan starts
    TASK = "task"  # a task starts
    MESSAGE = "message"  # an operator line, nothing else
    ROUTE = "route"  # the UAV's search route
    WAYPOINT = "waypoint"  # the UAV heads for the next waypoint of its route
    PROGRESS = "progress"  # the UGV's distance left to its goal
    PATH = "path"  # the UGV's planned (or re-planned) path
    LANDMARK = "landmark"  # a digit seen for the first time
    RESULT = "result"  # a task ended
    DONE = "done"  # a plan ended (or was refused)
    STOP = "stop"  # the operator stopped the robots


def _points(points: tuple[Point, ...]) -> list[list[float]]:
    return [[float(x), float(y)] for x, y in points]


@dataclass(frozen=True, kw_only=True)
class MissionEvent:
    kind: ClassVar[EventKind]
    message: str = ""
    robot: str | None = None
    task: str | None = None

    def data(self) -> dict[str, Any]:
        """The payload as JSON-able values."""
        return {}


@dataclass(frozen=True, kw_only=True)
class PlanStarted(MissionEvent):
    kind = EventKind.PLAN
    tasks: tuple[Task, ...]

    def data(self) -> dict[str, Any]:
        return {"tasks": [t.to_dict() for t in self.tasks]}


@dataclass(frozen=True, kw_only=True)
class TaskStarted(MissionEvent):
    kind = EventKind.TASK
    code: Task

    def data(self) -> dict[str, Any]:
        return {"params": dict(self.code.params)}


@dataclass(frozen=True, kw_only=True)
class Note(MissionEvent):
    kind = EventKind.MESSAGE


@dataclass(frozen=True, kw_only=True)
class SearchRoute(MissionEvent):
    kind = EventKind.ROUTE
    number: int
    altitude: float  # [m]
    waypoints: tuple[Point, ...]  # [m]

    def data(self) -> dict[str, Any]:
        return {"number": self.number, "altitude": self.altitude,
                "waypoints": _points(self.waypoints)}


@dataclass(frozen=True, kw_only=True)
class WaypointProgress(MissionEvent):
    kind = EventKind.WAYPOINT
    waypoint: int  # index of the waypoint flown to now
    waypoints: int  # of this many
    frames: int = 0  # camera frames looked at so far

    def data(self) -> dict[str, Any]:
        return {"waypoint": self.waypoint, "waypoints": self.waypoints, "frames": self.frames}


@dataclass(frozen=True, kw_only=True)
class GoalProgress(MissionEvent):
    kind = EventKind.PROGRESS
    x: float  # [m] the robot layer's pose estimate
    y: float
    yaw: float  # [rad]
    remaining: float  # [m] straight-line distance left to the goal

    def data(self) -> dict[str, Any]:
        return {"x": self.x, "y": self.y, "yaw": self.yaw, "remaining": self.remaining}


@dataclass(frozen=True, kw_only=True)
class PathPlanned(MissionEvent):
    kind = EventKind.PATH
    path: tuple[Point, ...]  # [m]
    replans: int = 0

    def data(self) -> dict[str, Any]:
        return {"path": _points(self.path), "replans": self.replans}


@dataclass(frozen=True, kw_only=True)
class LandmarkFound(MissionEvent):
    kind = EventKind.LANDMARK
    landmark: Landmark

    def data(self) -> dict[str, Any]:
        return dict(self.landmark.to_dict())


@dataclass(frozen=True, kw_only=True)
class TaskFinished(MissionEvent):
    kind = EventKind.RESULT
    result: TaskResult

    def data(self) -> dict[str, Any]:
        return self.result.to_dict()


@dataclass(frozen=True, kw_only=True)
class PlanDone(MissionEvent):
    kind = EventKind.DONE
    success: bool

    def data(self) -> dict[str, Any]:
        return {"success": self.success}


@dataclass(frozen=True, kw_only=True)
class Stopped(MissionEvent):
    kind = EventKind.STOP
    action: str  # "stop", "hold" or "land"

    def data(self) -> dict[str, Any]:
        return {"action": self.action}


__all__ = ["EventKind", "GoalProgress", "LandmarkFound", "MissionEvent", "Note", "PathPlanned",
           "PlanDone", "PlanStarted", "SearchRoute", "Stopped", "TaskFinished", "TaskStarted",
           "WaypointProgress"]
