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

from multibot.domain.fleet import robot_type
from multibot.domain.tasks import Task
from multibot.robots.control.limits import check_params
from multibot.robots.control.state import NavState
from multibot.robots.control.uav import UavPilot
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
        self.name = code.robot  # the robot that carries it out (``uav``, ``uav2``, ...)
        self.part = (0, 1)  # searchNum: the share of the area this UAV searches (k of n)
        self.partners: tuple[str, ...] = ()  # searchNum: the other UAVs of the same search

    @property
    def robots(self) -> tuple[str, ...]:
        """The robots this task drives (pre-empting one of them ends it)."""
        return (self.name,)

    def check(self) -> None:
        """Refuse (``SafetyError``) a task the robot layer must not start; no robot moves."""
        check_params(self.layer.library, self.layer.limits, robot_type(self.code.robot),
                     self.code.task, dict(self.params))

    @abstractmethod
    def run(self) -> dict[str, Any]:
        """Carry the task out; return the result's data, or raise :class:`TaskFailed`."""

    def deadline(self) -> float:
        """``timeout`` from now, longer on a site more than 40 m a side (its distances)."""
        return self.layer.now() + self.timeout * max(1.0, self.layer.site.size / 40.0)


def run_until(layer: RobotLayer, step: Callable[[], NavState], deadline: float,
              what: str, robot: str) -> None:
    """Call ``step`` once per control period (a step of ``robot``) until it reports ARRIVED;
    raise :class:`TaskFailed` on FAILED or past ``deadline`` [s]."""
    while True:
        with layer.control(robot):
            state = step()
            if state is NavState.ARRIVED:
                return
            if state is NavState.FAILED:
                raise TaskFailed(f"{what} failed")
            if layer.now() > deadline:
                layer.halt(robot=robot)
                raise TaskFailed(f"{what} timed out")
        layer.sleep()


def ensure_flying(layer: RobotLayer, uav: UavPilot, deadline: float,
                  altitude: float | None = None, clear_height: float | None = None) -> None:
    """A UAV asked to fly while landed takes off by itself (shared/CONTRACT.md).

    Returns once it is flying at ``altitude`` (default: the default altitude, on its layer),
    or, with ``clear_height`` [m], as soon as it has climbed that high (the caller's
    set-points then carry the climb on)."""
    if uav.flying():
        return
    name = uav.driver.name
    alt = altitude if altitude is not None else \
        layer.altitude_for(name, layer.config.uav.default_altitude)
    layer.limits.check_altitude(alt)
    which = "The UAV" if len(layer.pilots) == 1 else name
    layer.say(f"{which} is on the ground; taking off to {alt:.1f} m first.", robot=name)
    with layer.control(name):
        uav.begin_takeoff(alt)

    def step() -> NavState:
        if clear_height is not None and uav.odometry().pose.z >= clear_height:
            return NavState.ARRIVED
        return uav.step_takeoff()

    run_until(layer, step, deadline, "take-off", name)
