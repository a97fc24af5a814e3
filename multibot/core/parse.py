"""Task split: the preprocessed reply to task codes (paper Equation 3: CodeMission =
TaskSplit(ProMission)).

One reply format for every backend (multibot/core/rules.py):

    {"tasks": [{"robot": ..., "task": ..., "params": {...}}, ...]}    the plan, in order
    {"tasks": [], "error": "why"}                                      a refusal by the model

Also read, because models write them: a bare list of tasks, a single task object, Python
literals (single quotes, True/None) and trailing commas. The first JSON value in the text that
has one of these shapes wins. Parameter values are passed on as the model wrote them:
``multibot/core/validate.py`` checks and converts them against the library.
"""

from __future__ import annotations

import ast
import json
import re
from typing import Any

from multibot.core.preprocess import preprocess
from multibot.domain.errors import ParseError, RefusalError
from multibot.domain.tasks import Task

MAX_TASKS = 16  # a longer plan is refused rather than truncated
MAX_STARTS = 64  # opening brackets tried as the start of the plan (bounds the work on junk)
_PARAM_KEYS = ("params", "parameters", "args", "arguments")
_TRAILING_COMMA = re.compile(r",\s*([}\]])")
_DECODER = json.JSONDecoder()


class ModelRefusal(RefusalError):
    """The model itself answered that the command cannot be carried out."""


def _decode_at(text: str, start: int) -> Any:
    """The JSON (or Python-literal) value that begins at ``text[start]``; raises ValueError."""
    try:
        return _DECODER.raw_decode(text, start)[0]
    except (ValueError, RecursionError):
        pass
    # Lenient second pass: trailing commas, single quotes, True/False/None.
    depth, end, quote = 0, -1, ""
    for i in range(start, len(text)):
        ch = text[i]
        if quote:
            if ch == quote and text[i - 1] != "\\":
                quote = ""
        elif ch in "\"'":
            quote = ch
        elif ch in "{[":
            depth += 1
        elif ch in "}]":
            depth -= 1
            if depth == 0:
                end = i
                break
    if end < 0:
        raise ValueError("unbalanced brackets")
    chunk = _TRAILING_COMMA.sub(r"\1", text[start:end + 1])
    try:
        return json.loads(chunk)
    except (ValueError, RecursionError):
        pass
    try:
        return ast.literal_eval(chunk)
    except Exception as exc:  # noqa: BLE001 - literal_eval raises many kinds on junk
        raise ValueError(str(exc)) from None


def _plan_shaped(value: Any) -> bool:
    if isinstance(value, dict):
        return "tasks" in value or "robot" in value or "error" in value
    return isinstance(value, list) and all(isinstance(v, dict) for v in value)


def top_level_starts(text: str) -> list[int]:
    """Positions of the opening brackets that are not inside another bracket (or a string).

    Only these may start the plan: an inner object of a truncated reply (``{"tasks": [{...},
    {"robot": "uav", "ta``) must not pass for a plan of its own.
    """
    out, depth, in_string, escaped = [], 0, False, False
    for i, ch in enumerate(text):
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in "{[":
            if depth == 0:
                out.append(i)
                if len(out) >= MAX_STARTS:
                    break
            depth += 1
        elif ch in "}]":
            depth = max(0, depth - 1)
    return out


def find_plan_value(text: str) -> Any:
    """The first top-level value in ``text`` that decodes and looks like a plan; raises
    ParseError."""
    for start in top_level_starts(text):
        try:
            value = _decode_at(text, start)
        except ValueError:
            continue
        if _plan_shaped(value):
            return value
    raise ParseError("the reply holds no task list in the expected format "
                     '({"tasks": [{"robot": ..., "task": ..., "params": {...}}]})')


def _task(item: Any, index: int) -> Task:
    where = f"task {index}"
    if not isinstance(item, dict):
        raise ParseError(f"{where} is not an object: {item!r:.60}")
    robot, name = item.get("robot"), item.get("task")
    if not isinstance(robot, str) or not robot.strip():
        raise ParseError(f"{where} has no robot name")
    if not isinstance(name, str) or not name.strip():
        raise ParseError(f"{where} ({robot}) has no task name")
    params: Any = {}
    for key in _PARAM_KEYS:
        if key in item:
            params = item[key]
            break
    if params is None:
        params = {}
    if not isinstance(params, dict):
        raise ParseError(f"{where} ({robot}.{name}): params must be an object, got {params!r:.60}")
    extra = set(item) - {"robot", "task", "after", *_PARAM_KEYS}
    if extra:
        names = ", ".join(map(str, extra))
        raise ParseError(f"{where} ({robot}.{name}): unexpected field(s) {names}")
    after = item.get("after")
    if after is not None and not isinstance(after, list):
        raise ParseError(f"{where} ({robot}.{name}): after must be a list of task indices")
    return Task(robot.strip(), name.strip(), {str(k): v for k, v in params.items()},
                None if after is None else tuple(after))


def split_tasks(value: Any) -> list[Task]:
    """Task codes from a decoded plan value. Raises ModelRefusal or ParseError."""
    if isinstance(value, dict) and "tasks" not in value and "robot" in value:
        value = [value]
    if isinstance(value, dict):
        items, error = value.get("tasks"), value.get("error")
        if items is None:
            items = []
        if not isinstance(items, list):
            raise ParseError('"tasks" must be a list')
        if error not in (None, "") and items:
            raise ParseError('the reply has both tasks and an "error"; give one of them')
        if not items:
            reason = str(error).strip() if error not in (None, "") else ""
            raise ModelRefusal(reason or "the model found no task in the command")
    else:
        items = value
    if not items:
        raise ModelRefusal("the model found no task in the command")
    if len(items) > MAX_TASKS:
        raise ParseError(f"{len(items)} tasks is more than the {MAX_TASKS} a plan may have")
    return [_task(item, i + 1) for i, item in enumerate(items)]


def parse_reply(text: str) -> list[Task]:
    """Preprocess ``text`` and split it into task codes (unvalidated).

    Raises ``ModelRefusal`` (a ``RefusalError``) when the reply is a refusal, ``ParseError`` when
    it cannot be read.
    """
    if not isinstance(text, str):
        raise ParseError(f"the reply is not text: {type(text).__name__}")
    return split_tasks(find_plan_value(preprocess(text)))
