"""Validation of task codes against the competency library, before anything can move.

Every check is a refusal with a reason for the operator (``ValidationError``):

- an unknown robot (robot aliases of the library, e.g. ``drone``, name the robot they alias);
- an unknown task for that robot (a ground robot given an aerial task: "cannot fly");
- missing or extra parameters (an altitude given to a ground robot: "cannot fly");
- wrong types: booleans, lists, text that is not a number, NaN and infinities;
- an ``int`` parameter that is not a whole number, or outside its ``min``/``max`` (digits 1-9);
- a coordinate outside the arena (``bounds: arena``, less the margin);
- an altitude (``altitude`` / ``z``) outside the robot's ``limits.altitude_min/max``.

Coercions, the only ones: a numeric string (``"3"``, ``"-2.5"``) is read as the number it
spells; a whole float (``3.0``) for an ``int`` parameter becomes ``3``; an ``int`` for a
``float`` parameter becomes a float; ``null`` for an optional parameter means not given.
Task names match case-insensitively (``searchnum``).
The result has canonical robot and task names and typed parameters.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Iterable
from typing import Any

from multibot.domain.competency import CompetencyLibrary, ParamSpec, RobotSpec
from multibot.domain.errors import ValidationError
from multibot.domain.fleet import robot_type
from multibot.domain.tasks import ParamValue, Task

ALTITUDE_PARAMS = frozenset({"altitude", "z"})  # parameters that are an altitude [m]


class LimitError(ValidationError):
    """A value outside a limit of the library (a range, the arena, the ceiling, a ground robot
    asked to fly). The planner lets it stand without a repair turn: the value is most likely
    what the operator asked for, and a "repaired" value would move a robot on a guess."""


_NUMERIC = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")


def _hint(word: str, choices: Iterable[str]) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


_NUMBERED = re.compile(r"(.*?)[\s_-]*([1-9][0-9]?)")


def _robot_type(key: str, library: CompetencyLibrary) -> str | None:
    for rname, robot in library.robots.items():
        if key == rname.lower() or key in (a.lower() for a in robot.aliases):
            return rname
    return None


def resolve_robot(name: str, library: CompetencyLibrary) -> str:
    """The library's name for ``name`` (itself or an alias, any case), or, at a site with a
    fleet, the robot it names (``uav2``, ``drone 2``) or the type for the core to allocate
    (``uav``, ``drone``: any UAV); raises ValidationError."""
    key = name.strip().lower()
    kind = _robot_type(key, library)
    if kind is not None:
        return kind
    m = _NUMBERED.fullmatch(key)
    if m is not None:
        kind = _robot_type(m.group(1), library)
        robot = f"{kind}{int(m.group(2))}"
        if kind is not None and robot in library.fleet:
            return robot
        if kind is not None:
            have = ", ".join(library.instances(kind))
            raise ValidationError(f"unknown robot {name!r}: the {kind.upper()}s here are {have}")
    names = list(library.fleet or library.robots)
    raise ValidationError(f"unknown robot {name!r}{_hint(key, names)}; "
                          f"the robots are {', '.join(names)}")


def _aerial_tasks(library: CompetencyLibrary) -> set[str]:
    return {t.lower() for r in library.robots.values() if r.kind == "aerial" for t in r.tasks}


def resolve_task(robot: str, name: str, library: CompetencyLibrary) -> str:
    spec = library.robots[robot]
    for tname in spec.tasks:
        if tname.lower() == name.strip().lower():
            return tname
    if spec.kind == "ground" and name.strip().lower() in _aerial_tasks(library):
        raise LimitError(f"{robot} is a ground robot and cannot fly (no task {name!r})")
    raise ValidationError(f"{robot} has no task {name!r}{_hint(name, spec.tasks)}; "
                          f"its tasks are {', '.join(spec.tasks)}")


def to_number(value: Any, what: str) -> float | int:
    """``value`` as a finite int or float; raises ValidationError (see the module docstring)."""
    if isinstance(value, bool):
        raise ValidationError(f"{what} must be a number, not a boolean ({value})")
    if isinstance(value, str):
        text = value.strip()
        if not _NUMERIC.fullmatch(text) or len(text) > 32:
            raise ValidationError(f"{what} must be a number, got the text {value!r:.40}")
        value = float(text) if any(c in text for c in ".eE") else int(text)
    if isinstance(value, int):
        return value
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValidationError(f"{what} must be a finite number, got {value}")
        return value
    raise ValidationError(f"{what} must be a number, got {type(value).__name__}")


def _fmt(v: float) -> str:
    return f"{v:g}"


def check_param(name: str, value: Any, spec: ParamSpec, robot: RobotSpec,
                library: CompetencyLibrary, where: str) -> ParamValue:
    """One parameter, checked and converted to its declared type."""
    what = f"{where}: {name}"
    number = to_number(value, what)
    if spec.type == "int":
        if isinstance(number, float):
            if not number.is_integer():
                raise ValidationError(f"{what} must be a whole number, got {_fmt(number)}")
            number = int(number)
    else:
        if abs(number) > 1e9:
            raise LimitError(f"{what} = {number:g} is out of any range")
        number = float(number)
    if spec.min is not None and number < spec.min or spec.max is not None and number > spec.max:
        low = _fmt(spec.min) if spec.min is not None else "-inf"
        high = _fmt(spec.max) if spec.max is not None else "inf"
        label = "the number" if name == "number" else name
        raise LimitError(f"{where}: {label} {_fmt(number)} is outside {low}-{high}")
    if spec.bounds == "arena":
        h = library.arena.half_extent
        if not -h <= number <= h:
            raise LimitError(f"{what} = {_fmt(number)} m is outside the arena "
                                  f"(|{name}| <= {_fmt(h)} m)")
    if name in ALTITUDE_PARAMS:
        lim = robot.limits
        if lim.altitude_max is not None and number > lim.altitude_max:
            raise LimitError(f"{what}: altitude {_fmt(number)} m is above the ceiling of "
                                  f"{_fmt(lim.altitude_max)} m")
        if lim.altitude_min is not None and number < lim.altitude_min:
            raise LimitError(f"{what}: altitude {_fmt(number)} m is below the minimum of "
                                  f"{_fmt(lim.altitude_min)} m")
    return number


def validate_task(task: Task, library: CompetencyLibrary, index: int = 1) -> Task:
    """One task code, checked against the library; returns it in canonical form."""
    if not isinstance(task.robot, str) or not isinstance(task.task, str):
        raise ValidationError(f"task {index}: robot and task must be names")
    robot = resolve_robot(task.robot, library)
    kind = robot_type(robot)
    name = resolve_task(kind, task.task, library)
    rspec = library.robots[kind]
    spec = rspec.tasks[name]
    where = f"task {index} ({robot}.{name})"
    if not isinstance(task.params, dict):
        raise ValidationError(f"{where}: params must be an object")
    given = {k: v for k, v in task.params.items()  # null for an optional parameter = not given
             if not (v is None and k in spec.params and not spec.params[k].required)}
    extra = [k for k in given if k not in spec.params]
    if rspec.kind == "ground" and any(str(k) in ALTITUDE_PARAMS for k in extra):
        raise LimitError(f"{where}: {robot} is a ground robot and cannot fly "
                              f"(altitude given)")
    if extra:
        raise ValidationError(f"{where}: unexpected parameter(s) {', '.join(map(str, extra))}; "
                              f"it takes {', '.join(spec.params) or 'none'}")
    missing = [k for k, p in spec.params.items() if p.required and k not in given]
    if missing:
        raise ValidationError(f"{where}: missing parameter(s) {', '.join(missing)}")
    params = {k: check_param(k, given[k], p, rspec, library, where)
              for k, p in spec.params.items() if k in given}
    return Task(robot, name, params, check_after(task.after, index, where))


def check_after(after: Any, index: int, where: str) -> tuple[int, ...] | None:
    """``after`` of task ``index`` (1-based) as a tuple of 0-based indices of earlier tasks,
    each once; None stays None (it waits for the task before)."""
    if after is None:
        return None
    if not isinstance(after, list | tuple) or len(after) > 64:
        raise ValidationError(f"{where}: after must be a list of task indices")
    out: list[int] = []
    for j in after:
        if isinstance(j, bool) or not isinstance(j, int) or not 0 <= j < index - 1:
            raise ValidationError(f"{where}: after [{j!r}]: a task can only wait for tasks "
                                  f"before it (0-based indices 0-{index - 2})" if index > 1 else
                                  f"{where}: the first task waits for nothing (after [])")
        if j not in out:
            out.append(j)
    return tuple(out)


def validate_tasks(tasks: Iterable[Task], library: CompetencyLibrary) -> tuple[Task, ...]:
    """Every task code of a plan, in order; the first bad one refuses the whole plan."""
    out = tuple(validate_task(t, library, i + 1) for i, t in enumerate(tasks))
    if not out:
        raise ValidationError("the plan has no tasks")
    return out
