"""Rules message organize: the rule text sent to the language model (paper §2.2.1, Figure 4).

The rule text is spliced from three parts: the System Description and the Concluding Text
(fixed prose, from the library's ``system`` section) around the Robotics Competency Library
(Missions, Parameters, Examples), which is generated from ``data/competency.yaml``. The reply
format that every backend must produce is stated here, in code, so that a library edit cannot
remove it (STYLE.md §5):

    {"tasks": [{"robot": "uav", "task": "searchNum", "params": {"number": 3}}]}
    {"tasks": [], "error": "why the command cannot be carried out"}

Everything is a pure function of the library so that backends (and the NLU area) can reuse the
pieces: ``rule_text`` (the whole system message), ``example_pairs`` (command -> canonical
reply, for few-shot chat turns), ``reply_json`` (the canonical reply text for task codes).
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import dataclass

from multibot.domain.competency import CompetencyLibrary, ParamSpec
from multibot.domain.language import Message
from multibot.domain.tasks import Task

REPLY_FORMAT = (
    'Reply with one JSON object and nothing else: {"tasks": [{"robot": ROBOT, "task": TASK, '
    '"params": {NAME: NUMBER}}]} with the tasks in execution order, or {"tasks": [], "error": '
    '"REASON"} when the command cannot be carried out.'
)

REPAIR_PREFIX = "Your answer was rejected:"
REPAIR_TEMPLATE = (
    REPAIR_PREFIX + " {reason}. Answer the same command again with corrected task codes, as "
    'one JSON object {{"tasks": [...]}}, or {{"tasks": [], "error": "REASON"}} if it cannot be '
    "carried out."
)

# Refusal examples appended to the library's own (the library holds only successful ones).
REFUSAL_EXAMPLES: tuple[tuple[str, str], ...] = (
    ("the car flies to 5 meters", "ugv is a ground robot and cannot fly"),
    ("UAV looks for the number 12", "the number 12 is outside 1-9"),
)


def reply_json(tasks: Iterable[Task], error: str | None = None) -> str:
    """The canonical reply text for ``tasks`` (or for a refusal), as the model should write it."""
    out: dict[str, object] = {"tasks": [t.to_dict() for t in tasks]}
    if error is not None:
        out["error"] = error
    return json.dumps(out, separators=(", ", ": "))


def _number(value: float) -> str:
    return f"{value:g}"


def describe_param(name: str, spec: ParamSpec, library: CompetencyLibrary) -> str:
    """One line of the Parameters section, e.g. ``number (int, 1 to 9, required): ...``."""
    parts: list[str] = [spec.type]
    if spec.unit:
        parts.append(spec.unit)
    if spec.bounds == "arena":
        h = library.arena.half_extent
        parts.append(f"{_number(-h)} to {_number(h)}")
    elif spec.min is not None and spec.max is not None:
        parts.append(f"{_number(spec.min)} to {_number(spec.max)}")
    parts.append("required" if spec.required else "optional")
    text = f"{name} ({', '.join(parts)})"
    return f"{text}: {spec.description}" if spec.description else text


def missions_section(library: CompetencyLibrary) -> str:
    lines = ["Missions (the robots and the tasks each one can do):"]
    for rname, robot in library.robots.items():
        others = [a for a in robot.aliases if a != rname]
        alias = f"; the operator may call it {', '.join(others)}" if others else ""
        lines.append(f"- robot {rname!r} ({robot.kind}{alias}): {robot.description}")
        for tname, task in robot.tasks.items():
            lines.append(f"  - task {tname!r}: {task.description}")
    return "\n".join(lines)


def fleet_section(library: CompetencyLibrary) -> str:
    """The robots of a site with several robots of a type, and how to name and order them
    (empty for one robot per type: the rule text is then as it has always been)."""
    if not library.fleet:
        return ""
    kinds = [f"{', '.join(library.instances(r))} (robot {r!r})" for r in library.robots
             if library.instances(r)]
    return "\n".join([
        f"Fleet (the robots at this site): {'; '.join(kinds)}.",
        'Write a robot\'s own name ("robot": "uav2") when the operator names one ("drone 2", '
        '"the second UAV"); write the type ("robot": "uav") when any robot of that type will '
        "do: the core gives the task to the one that can do it soonest. For \"both drones\" or "
        '"all robots", one task per robot.',
        'Tasks run one after another. A task may carry "after": [i, ...], the 0-based indices of '
        'the earlier tasks it waits for; "after": [] starts it at once, at the same time as the '
        'tasks before it ("while", "at the same time", "meanwhile", "both ... and ...").',
    ])


def parameters_section(library: CompetencyLibrary) -> str:
    lines = ["Parameters (numbers only; coordinates in metres):"]
    for rname, robot in library.robots.items():
        for tname, task in robot.tasks.items():
            if not task.params:
                lines.append(f"- {rname}.{tname}: no parameters")
                continue
            described = "; ".join(describe_param(n, s, library) for n, s in task.params.items())
            lines.append(f"- {rname}.{tname}: {described}")
    return "\n".join(lines)


def example_pairs(library: CompetencyLibrary, *, refusals: bool = True) -> list[tuple[str, str]]:
    """(command, canonical reply) for every example of the library, then the refusal examples."""
    pairs = [
        (ex.command, reply_json(Task(c.robot, c.task, dict(c.params)) for c in ex.tasks))
        for ex in library.examples()
    ]
    if refusals:
        pairs += [(cmd, reply_json((), why)) for cmd, why in REFUSAL_EXAMPLES]
    return pairs


def examples_section(library: CompetencyLibrary) -> str:
    lines = ["Examples:"]
    for command, reply in example_pairs(library):
        lines.append(f"Command: {command}\nAnswer: {reply}")
    return "\n".join(lines)


@dataclass(frozen=True)
class RuleText:
    """The named sections of Figure 4, in splice order."""

    system_description: str
    missions: str
    fleet: str
    parameters: str
    examples: str
    concluding: str

    def render(self) -> str:
        parts = (self.system_description, "Robotics Competency Library.", self.missions,
                 self.fleet, self.parameters, self.examples, self.concluding)
        return "\n\n".join(p for p in parts if p)


def build_rules(library: CompetencyLibrary, *, examples: bool = True) -> RuleText:
    """The rule text's sections for ``library`` (``examples=False`` leaves the Examples out,
    for backends that give them as chat turns instead)."""
    return RuleText(
        system_description=library.system.description.strip(),
        missions=missions_section(library),
        fleet=fleet_section(library),
        parameters=parameters_section(library),
        examples=examples_section(library) if examples else "",
        concluding=f"{library.system.concluding.strip()}\n{REPLY_FORMAT}",
    )


def rule_text(library: CompetencyLibrary, *, examples: bool = True) -> str:
    """The whole system message (Figure 4)."""
    return build_rules(library, examples=examples).render()


def repair_message(reason: str) -> Message:
    """The user turn that sends a rejected reply's reason back to the model."""
    return Message("user", REPAIR_TEMPLATE.format(reason=reason.rstrip(".")))


def operator_command(messages: list[Message]) -> str:
    """The operator's command in a planner chat: the last user turn that is not a repair turn."""
    for m in reversed(messages):
        if m.role == "user" and not m.content.startswith(REPAIR_PREFIX):
            return m.content
    return ""


def few_shot_messages(library: CompetencyLibrary) -> list[Message]:
    """The library's examples as (user, assistant) chat turns, for small local models."""
    out: list[Message] = []
    for command, reply in example_pairs(library):
        out += [Message("user", command), Message("assistant", reply)]
    return out
