"""Task handlers (paper "Execution Mission", Figure 7): one class per (robot, task) code."""

from multibot.robots.missions import uav_tasks, ugv_tasks  # noqa: F401  (registration)
from multibot.robots.missions.base import TaskHandler


def handler_for(robot: str, task: str) -> type[TaskHandler] | None:
    """The registered handler class for a task code (the built-in handlers are imported above)."""
    return TaskHandler.registry.get((robot, task))
