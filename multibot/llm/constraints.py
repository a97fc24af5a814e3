"""Output constraints generated from the competency library: a GBNF grammar and a JSON Schema.

Both describe exactly the reply format of ``multibot/core/rules.py`` for the robots, tasks and
parameters of the library, so that constrained decoding cannot produce an unknown robot, task
or parameter:

- ``plan_grammar(library)``: GBNF for llama.cpp (``LlamaGrammar.from_string``). Robot names,
  the task names of each robot, the parameter names of each task (required ones always, optional
  ones in any subset, in library order), number literals of bounded length, at most
  ``max_tasks`` tasks, and a refusal branch with a bounded reason. Whitespace is at most one
  space, so decoding cannot loop on it.
- ``plan_json_schema(library)``: the same as JSON Schema, for servers with structured output.

Number ranges are deliberately *not* enforced by the grammar: a literal may have one digit more
than its range needs, so that "look for the number 12" can be written as 12 and refused by
validation (``multibot/core/validate.py``, which runs on every reply whatever produced it),
instead of being forced into a digit that would move a robot on a guess.
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Iterable
from typing import Any

from multibot.domain.competency import CompetencyLibrary, ParamSpec

MAX_TASKS = 8
MAX_REASON_CHARS = 100


def _lit(text: str) -> str:
    """A GBNF string literal for ``text`` (a JSON token, so its quotes are part of it)."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _rule_name(*parts: str) -> str:
    return "-".join(re.sub(r"[^a-zA-Z0-9]", "-", p) for p in parts).lower()


def number_literals(spec: ParamSpec, numbers: Iterable[float]) -> list[str]:
    """The JSON literals of ``numbers`` that fit the parameter's type (``int``: whole ones)."""
    out: list[str] = []
    for v in numbers:
        if not math.isfinite(v):
            continue
        if float(v).is_integer():
            forms = [str(int(v))] + ([] if spec.type == "int" else [f"{int(v)}.0"])
        elif spec.type == "int":
            continue
        else:
            forms = [repr(float(v))]
        out += [f for f in forms if f not in out]
    return out


def number_rule(spec: ParamSpec, numbers: Iterable[float] | None = None) -> str | None:
    """The GBNF body for one parameter's value; with ``numbers``, only those literals (None
    when none of them fits)."""
    if numbers is not None:
        literals = number_literals(spec, numbers)
        return " | ".join(_lit(x) for x in literals) if literals else None
    if spec.type == "int":
        bound = max(abs(spec.min or 0), abs(spec.max or 0)) if spec.max is not None else 999
        width = len(str(int(bound))) + 1  # one digit more than the range, see the docstring
        return f'"-"? [0-9]{{1,{width}}}'
    return '"-"? [0-9]{1,3} ("." [0-9]{1,2})?'


def _param_subsets(params: dict[str, ParamSpec]) -> list[list[str]]:
    """Every allowed list of parameter names: the required ones plus any optional subset."""
    optional = [n for n, p in params.items() if not p.required]
    out = []
    for k in range(len(optional) + 1):
        for chosen in itertools.combinations(optional, k):
            out.append([n for n, p in params.items() if p.required or n in chosen])
    return out


def plan_grammar(library: CompetencyLibrary, *, max_tasks: int = MAX_TASKS,
                 numbers: Iterable[float] | None = None,
                 robots: Iterable[str] | None = None) -> str:
    """GBNF for a reply of the library's task codes (root rule ``root``).

    ``numbers``: the numbers of the operator's command. Given, a parameter value can only be one
    of them, so the model cannot invent a coordinate or a digit; a task whose required
    parameters none of them fits is left out of the grammar (with nothing left: only the
    refusal branch). ``robots``: only these robots (e.g. those the command names).
    """
    keep = None if robots is None else set(robots)
    nums = None if numbers is None else list(numbers)
    rules: dict[str, str] = {}
    colon, comma = 'ws ":" ws', 'ws "," ws'
    robot_alts = []
    for rname, robot in library.robots.items():
        if keep is not None and rname not in keep:
            continue
        task_alts = []
        for tname, task in robot.tasks.items():
            value_rules = {}
            for pname, pspec in task.params.items():
                body = number_rule(pspec, nums)
                if body is None:
                    continue
                vr = _rule_name("v", rname, tname, pname)
                rules[vr] = body
                value_rules[pname] = vr
            subsets = []
            for names in _param_subsets(task.params):
                if any(n not in value_rules for n in names):
                    continue
                body = f" {comma} ".join(f"{_lit(_json(n))} {colon} {value_rules[n]}"
                                         for n in names)
                subsets.append(f'"{{" ws {body} ws "}}"' if body else '"{" ws "}"')
            if not subsets:
                continue
            pr = _rule_name("p", rname, tname)
            rules[pr] = " | ".join(subsets)
            tr = _rule_name("t", rname, tname)
            rules[tr] = f'{_lit(_json(tname))} {comma} {_lit(_json("params"))} {colon} {pr}'
            task_alts.append(tr)
        if not task_alts:
            continue
        rr = _rule_name("r", rname)
        rules[rr] = (f'{_lit(_json(rname))} {comma} {_lit(_json("task"))} {colon} '
                     f'({" | ".join(task_alts)})')
        robot_alts.append(rr)
    head = {
        "root": f'"{{" ws {_lit(_json("tasks"))} {colon} '
                f'({"plan | refusal" if robot_alts else "refusal"}) ws "}}"',
        "plan": f'"[" ws task ({comma} task){{0,{max_tasks - 1}}} ws "]"',
        "refusal": f'"[" ws "]" {comma} {_lit(_json("error"))} {colon} reason',
        "reason": f'"\\"" [^"\\\\\\x00-\\x1f]{{1,{MAX_REASON_CHARS}}} "\\""',
        "task": f'"{{" ws {_lit(_json("robot"))} {colon} ({" | ".join(robot_alts)}) ws "}}"',
        "ws": '" "?',
    }
    if not robot_alts:
        del head["plan"], head["task"]
    return "\n".join(f"{name} ::= {body}" for name, body in {**head, **rules}.items()) + "\n"


def _json(name: str) -> str:
    return f'"{name}"'


def _param_schema(spec: ParamSpec, library: CompetencyLibrary) -> dict[str, Any]:
    out: dict[str, Any] = {"type": "integer" if spec.type == "int" else "number"}
    low, high = spec.min, spec.max
    if spec.bounds == "arena":
        low, high = -library.arena.half_extent, library.arena.half_extent
    if low is not None:
        out["minimum"] = low
    if high is not None:
        out["maximum"] = high
    if spec.description:
        out["description"] = spec.description + (f" [{spec.unit}]" if spec.unit else "")
    return out


def plan_json_schema(library: CompetencyLibrary, *, max_tasks: int = MAX_TASKS) -> dict[str, Any]:
    """JSON Schema for a reply of the library's task codes."""
    variants = []
    for rname, robot in library.robots.items():
        for tname, task in robot.tasks.items():
            variants.append({
                "type": "object",
                "properties": {
                    "robot": {"const": rname},
                    "task": {"const": tname},
                    "params": {
                        "type": "object",
                        "properties": {n: _param_schema(p, library)
                                       for n, p in task.params.items()},
                        "required": [n for n, p in task.params.items() if p.required],
                        "additionalProperties": False,
                    },
                },
                "required": ["robot", "task", "params"],
                "additionalProperties": False,
            })
    return {
        "type": "object",
        "properties": {
            "tasks": {"type": "array", "items": {"anyOf": variants}, "maxItems": max_tasks},
            "error": {"type": "string", "maxLength": MAX_REASON_CHARS},
        },
        "required": ["tasks"],
        "additionalProperties": False,
    }
