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
from typing import Any, ClassVar

from multibot.domain.tasks import Task
from multibot.robots.control.limits import check_params
from multibot.robots.control.state import NavState
from multibot.robots.layer import RobotLayer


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


def ensure_flying(layer: RobotLayer, deadline: float, altitude: float | None = None,
                  clear_height: float | None = None) -> None:
    """A UAV asked to fly while landed takes off by itself (shared/CONTRACT.md).

    Returns once it is flying at ``altitude``, or, with ``clear_height`` [m], as soon as it
    has climbed that high (the caller's set-points then carry the climb on)."""
    if layer.uav.flying():
        return
    alt = altitude if altitude is not None else layer.config.uav.default_altitude
    layer.limits.check_altitude(alt)
    layer.say(f"The UAV is on the ground; taking off to {alt:.1f} m first.", robot="uav")
    with layer.control():
        layer.uav.begin_takeoff(alt)

    def step() -> NavState:
        if clear_height is not None and layer.uav.odometry().pose.z >= clear_height:
            return NavState.ARRIVED
        return layer.uav.step_takeoff()

    run_until(layer, step, deadline, "take-off")
