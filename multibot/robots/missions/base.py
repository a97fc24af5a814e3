"""Task handlers ("Execution Mission", paper §2.2.2, Figure 7) and their registry.

One handler class per (robot, task) code; subclasses register themselves by their ``robot`` and
``task`` class attributes and a second class for the same code is rejected (STYLE.md §3). Adding a
task is a competency.yaml entry plus one handler. A handler's ``run`` returns a typed
:class:`TaskResult`, judged from the robot's own state (its pose estimate, its flight mode), never
from what the language model said.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import StrEnum
from typing import TYPE_CHECKING, Any, ClassVar

from multibot.core.tasks import Task
from multibot.robots.control.limits import check_params
from multibot.robots.control.state import NavState

if TYPE_CHECKING:
    from multibot.robots.layer import RobotLayer


class TaskStatus(StrEnum):
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    PREEMPTED = "preempted"


@dataclass(frozen=True)
class TaskResult:
    task: Task
    status: TaskStatus
    reason: str = ""
    data: dict[str, Any] = field(default_factory=dict)  # e.g. the found x, y of searchNum
    started: float = 0.0  # [s] sim time
    finished: float = 0.0  # [s]

    @property
    def success(self) -> bool:
        return self.status is TaskStatus.SUCCEEDED

    def to_dict(self) -> dict[str, Any]:
        """One entry of ``multibot run --json``'s ``results`` (shared/CONTRACT.md)."""
        out: dict[str, Any] = {"robot": self.task.robot, "task": self.task.task,
                               "success": self.success, "reason": self.reason,
                               "status": self.status.value}
        out.update(self.data)
        out["seconds"] = round(self.finished - self.started, 3)
        return out


class TaskFailed(Exception):
    """Raised inside a handler to end its task with a failure ``reason``."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


class TaskHandler(ABC):
    """Base type of the task handlers. ``run`` blocks until the task's completion flag."""

    robot: ClassVar[str]
    task: ClassVar[str]
    timeout: ClassVar[float] = 240.0  # [s] sim time before the task fails as timed out
    registry: ClassVar[dict[tuple[str, str], type[TaskHandler]]] = {}

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        robot, task = getattr(cls, "robot", None), cls.__dict__.get("task")
        if robot is None or task is None:  # an abstract intermediate class
            return
        key = (robot, task)
        if key in TaskHandler.registry:
            raise TypeError(f"task {robot}.{task} already has a handler: "
                            f"{TaskHandler.registry[key].__qualname__}")
        TaskHandler.registry[key] = cls

    def __init__(self, layer: RobotLayer, code: Task) -> None:
        self.layer = layer
        self.code = code
        self.params = code.params

    def check(self) -> None:
        """Refuse (``SafetyError``) a task the robot layer must not start; no robot moves."""
        check_params(self.layer.library, self.layer.limits, self.code.robot, self.code.task,
                     dict(self.params))

    @abstractmethod
    def run(self) -> dict[str, Any]:
        """Carry the task out; return the result's data, or raise :class:`TaskFailed`."""

    def deadline(self) -> float:
        """``timeout`` from now, longer on a site more than 40 m a side (its distances)."""
        return self.layer.now() + self.timeout * max(1.0, self.layer.site.size / 40.0)


def handler_for(robot: str, task: str) -> type[TaskHandler] | None:
    """The registered handler class for a task code (importing the built-in handlers)."""
    from multibot.robots.missions import uav_tasks, ugv_tasks  # noqa: F401  (registration)

    return TaskHandler.registry.get((robot, task))


def run_until(layer: RobotLayer, step: Callable[[], NavState], deadline: float,
              what: str) -> None:
    """Call ``step`` once per control period until it reports ARRIVED; raise
    :class:`TaskFailed` on FAILED or past ``deadline`` [s]."""
    while True:
        with layer.control():
            state = step()
            if state is NavState.ARRIVED:
                return
            if state is NavState.FAILED:
                raise TaskFailed(f"{what} failed")
            if layer.now() > deadline:
                layer.halt()
                raise TaskFailed(f"{what} timed out")
        layer.sleep()
