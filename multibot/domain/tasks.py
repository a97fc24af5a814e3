"""Task codes: the public contract between planner and dispatcher (shared/CONTRACT.md)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

ParamValue = int | float


@dataclass(frozen=True)
class Task:
    """One task code, e.g. ``Task("uav", "searchNum", {"number": 3})``."""

    robot: str
    task: str
    params: dict[str, ParamValue] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"robot": self.robot, "task": self.task, "params": dict(self.params)}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Task:
        return cls(str(data["robot"]), str(data["task"]), dict(data.get("params") or {}))

    def __str__(self) -> str:
        args = ", ".join(f"{k}={v}" for k, v in self.params.items())
        return f"{self.robot}.{self.task}({args})"


@dataclass(frozen=True)
class Plan:
    """An ordered list of tasks, or none and the reason why (a refusal)."""

    tasks: tuple[Task, ...] = ()
    error: str | None = None

    @property
    def ok(self) -> bool:
        return self.error is None

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"tasks": [t.to_dict() for t in self.tasks]}
        if self.error is not None:
            out["error"] = self.error
        return out
