"""Task codes: the public contract between planner and dispatcher (shared/CONTRACT.md), and
what became of a task once run (``TaskResult``, judged by the robot layer).

A task may carry ``after``, the 0-based indices of the tasks it waits for; without it, it waits
for the task before it, as in a plain ordered plan (``Plan.waits_for``). Tasks whose
dependencies are done may run at the same time."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

ParamValue = int | float


@dataclass(frozen=True)
class Task:
    """One task code, e.g. ``Task("uav", "searchNum", {"number": 3})``."""

    robot: str
    task: str
    params: dict[str, ParamValue] = field(default_factory=dict)
    after: tuple[int, ...] | None = None  # indices of the tasks it waits for (None: the one before)

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"robot": self.robot, "task": self.task, "params": dict(self.params)}
        if self.after is not None:
            out["after"] = list(self.after)
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Task:
        after = data.get("after")
        return cls(str(data["robot"]), str(data["task"]), dict(data.get("params") or {}),
                   None if after is None else tuple(after))

    def __str__(self) -> str:
        args = ", ".join(f"{k}={v}" for k, v in self.params.items())
        return f"{self.robot}.{self.task}({args})"


@dataclass(frozen=True)
class Plan:
    """An ordered list of tasks; with ``error``, a refusal and the reason why: the planner's
    (no tasks) or the robot layer's (its tasks, none of which runs). The one refusal shape."""

    tasks: tuple[Task, ...] = ()
    error: str | None = None
    # which robot the core chose for a task that named only a type, and why (one line each)
    assigned: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        return self.error is None

    def waits_for(self, index: int) -> tuple[int, ...]:
        """The indices of the tasks task ``index`` waits for."""
        after = self.tasks[index].after
        if after is not None:
            return after
        return (index - 1,) if index > 0 else ()

    @property
    def sequential(self) -> bool:
        """Whether every task waits for exactly the one before it (a plain ordered plan)."""
        return all(self.waits_for(i) == ((i - 1,) if i else ()) for i in range(len(self.tasks)))

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"tasks": [t.to_dict() for t in self.tasks]}
        if self.error is not None:
            out["error"] = self.error
        if self.assigned:
            out["assigned"] = list(self.assigned)
        return out


class TaskStatus(StrEnum):
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    PREEMPTED = "preempted"
    SKIPPED = "skipped"  # not run: a task it waits for did not succeed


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


# tasks whose repetition, right after itself, does nothing more (at the point, found, landed...)
IDEMPOTENT = frozenset({"takeoff", "goToPoint", "searchNum", "goPosition", "goToUavLoc",
                        "goToNum", "land", "returnToStart"})


def without_repeats(tasks: list[Task]) -> list[Task]:
    """``tasks`` without a task that repeats the one before it exactly, where doing it twice
    does nothing more than once (greedy decoding of a small model tends to write a step twice;
    "go to 5,5, then go to 5,5" moves no robot further). A repeated hold is kept: it waits
    twice as long."""
    out: list[Task] = []
    for t in tasks:
        if out and t.task in IDEMPOTENT and (t.robot, t.task, t.params) == (
                out[-1].robot, out[-1].task, out[-1].params):
            continue
        out.append(t)
    return out
