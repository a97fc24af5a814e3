"""Task codes pasted as the command: ``{"robot": "uav", "task": "takeoff", "params": {...}}``
or a list of them (``after`` too), as the contract writes them. They are taken as written (the
Clue Core still validates every one against the competency library); anything else that looks
like JSON is refused, never read as words."""

from __future__ import annotations

import json

from multibot.domain.errors import RefusalError
from multibot.domain.tasks import Task


def pasted_tasks(command: str) -> list[Task] | None:
    """The tasks of a command that is task codes in JSON, None if it is not JSON at all."""
    text = command.strip()
    if text[:1] not in ("{", "["):
        return None
    try:
        data = json.loads(text)
    except ValueError:
        if text.startswith("{"):
            raise RefusalError("the command looks like task codes but is not valid JSON: "
                               "nothing is done") from None
        return None  # "[3, 4]": a point in brackets, read as words
    items = data if isinstance(data, list) else [data]
    if isinstance(data, dict) and "tasks" in data:
        items = data["tasks"]  # a whole reply: {"tasks": [...]}
    if not isinstance(items, list) or not items or not all(isinstance(i, dict) for i in items):
        if isinstance(data, list) and all(isinstance(v, (int, float)) for v in data):
            return None  # "[3, 4]"
        raise RefusalError("pasted task codes must be objects with robot, task and params")
    tasks = []
    for item in items:
        robot, task, params = item.get("robot"), item.get("task"), item.get("params", {})
        if not isinstance(robot, str) or not isinstance(task, str) or not isinstance(params, dict) \
                or set(item) - {"robot", "task", "params", "after"}:
            raise RefusalError(f"not a task code: {json.dumps(item)[:80]} (robot, task, params)")
        after = item.get("after")
        if after is not None and not (isinstance(after, list) and all(
                isinstance(i, int) and not isinstance(i, bool) for i in after)):
            raise RefusalError(f"'after' must list task indices: {json.dumps(item)[:80]}")
        tasks.append(Task(robot, task, params, None if after is None else tuple(after)))
    return tasks
