"""Fleet phrases (a site with several robots of a type, ``CompetencyLibrary.fleet``).

Rules over the parser's tokens and tasks, applied only at such a site:

- "the second car", "the first drone": the ordinal names the robot (as "car 2" does);
- "both drones", "all drones", "all robots", "every robot": the task once per robot meant
  (of that type, or every robot that can do it), at the same time;
- "while", "at the same time", "meanwhile", "simultaneously", "in parallel", "both ... and":
  each robot's tasks run in order, the robots at the same time (``after``);
- both kinds in one command ("A while B, then C"): the steps that "then" (a sentence mark,
  "after that", ...) separates run one after the other, each step's robots as that step says:
  C waits for A and B, which run at once. Each step is parsed on its own (with the steps
  before it as context) only to learn its ``after``: its tasks must be those of the whole
  command, else the command stays one sequence, as does one whose parallel cue sits beside a
  subordinate clause ("once", "after", "when" ...).
"""

from __future__ import annotations

from collections.abc import Callable

from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import RefusalError
from multibot.domain.fleet import robot_type
from multibot.domain.tasks import Task
from multibot.nlu.normalize import index_token, index_value
from multibot.nlu.segment import split_strong

# (the tokens of one step, the tasks of the steps before it) -> its tasks
StepParser = Callable[[list[str], list[Task]], list[Task]]

ORDINALS = {"first": "1", "second": "2", "third": "3", "fourth": "4"}
OTHER_WORDS = frozenset({"other", "another"})
ALL_WORDS = frozenset({"both", "all", "every", "each"})
EVERYONE = frozenset({"robot", "robots", "everyone", "everybody", "team"})
PARALLEL_WORDS = frozenset({"while", "meanwhile", "simultaneously", "concurrently"})
PARALLEL_PHRASES = (("at", "the", "same", "time"), ("in", "parallel"), ("at", "once"))
SEQUENCE_WORDS = frozenset({"then", "after", "afterwards", "before", "once", "when", "finally",
                            "next", "later", "until"})


def fleet_tokens(tokens: list[str], robot_at: Callable[[list[str], int], tuple[str, int] | None],
                 instances: Callable[[str], list[str]] | None = None) -> list[str]:
    """"the second car goes" -> "the car <index 2> goes" (``robot_at(tokens, i)``: the robot
    type and name length if a robot name starts at ``i``); "the other car" -> the car that is
    not the one named before (``other_robot``; ``instances(type)``: the fleet's names of a
    type); a parallel cue ("while", "at the same time") -> "and", so that the parser sees two
    steps (``fleet_tasks`` then runs them at once)."""
    out: list[str] = []
    pending: str | None = None
    mentions: dict[str, tuple[int, int | None]] = {}  # type -> (end in out, index said or None)
    i = 0
    while i < len(tokens):
        tok = tokens[i]
        phrase = next((p for p in PARALLEL_PHRASES if tuple(tokens[i:i + len(p)]) == p), None)
        if phrase is not None or tok in PARALLEL_WORDS:
            out.append("and")
            i += len(phrase) if phrase is not None else 1
            continue
        if tok in ORDINALS and robot_at(tokens, i + 1):
            pending = ORDINALS[tok]
            i += 1
            continue
        found = robot_at(tokens, i + 1) if tok in OTHER_WORDS and instances else None
        if found is not None and instances is not None:
            kind, length = found
            if tok == "another":
                out.append("a")
            pending = other_robot(kind, instances(kind), mentions.get(kind), out)
            i += 1
            continue
        found = robot_at(tokens, i)
        if found is not None:
            kind, length = found
            out.extend(tokens[i:i + length])
            i += length
            said = index_value(tokens[i]) if i < len(tokens) else None
            if pending is not None:
                out.append(index_token(pending))
                said, pending = int(pending), None
            mentions[kind] = (len(out), said)
            continue
        out.append(tok)
        if pending is not None:
            out.append(index_token(pending))  # after the (one-word) robot name
            pending = None
        i += 1
    return out


def other_robot(kind: str, names: list[str], before: tuple[int, int | None] | None,
                out: list[str]) -> str | None:
    """The index of "the other <kind>": not the one mentioned ``before`` (at ``out``'s
    position, with the index it was given, if any). An unnamed earlier mention becomes robot 1
    (written into ``out``) and this one robot 2: an operator who says "the other" means two
    different robots, which allocation alone cannot promise. ``None``: no earlier mention
    ("another drone looks for 6": any drone)."""
    numbers = sorted(int(n[len(kind):]) for n in names if n[len(kind):].isdigit())
    if len(numbers) < 2:
        raise RefusalError(f"there is no other {kind}: the site has {', '.join(names) or 'none'}")
    if before is None:
        return None
    end, said = before
    if said is None:
        out.insert(end, index_token(str(numbers[0])))
        said = numbers[0]
    return str(next(n for n in numbers if n != said))


def _has_phrase(tokens: list[str], phrase: tuple[str, ...]) -> bool:
    n = len(phrase)
    return any(tuple(tokens[i:i + n]) == phrase for i in range(len(tokens) - n + 1))


def _everyone(tokens: list[str], library: CompetencyLibrary) -> set[str] | None:
    """The robot types "both/all X" speaks of ({"uav"}, or every type for "all robots")."""
    types: set[str] = set()
    aliases = {a.lower(): r for r, spec in library.robots.items() for a in [r, *spec.aliases]}
    for a, b in zip(tokens, tokens[1:], strict=False):
        if a not in ALL_WORDS:
            continue
        if b in EVERYONE:
            return set(library.robots)
        kind = aliases.get(b) or aliases.get(b[:-1] if b.endswith("s") else b)
        if kind is not None:
            types.add(kind)
    return types or None


def fleet_tasks(tasks: list[Task], tokens: list[str], library: CompetencyLibrary) -> list[Task]:
    """``tasks`` as the fleet phrases of ``tokens`` say (see the module docstring)."""
    groups: list[list[Task]] = [[t] for t in tasks]
    everyone = _everyone(tokens, library)
    if everyone:
        groups = []
        for t in tasks:
            kind = robot_type(t.robot)
            if t.robot == kind and everyone == set(library.robots):  # "all robots": who can
                groups.append([Task(n, t.task, dict(t.params)) for r, spec in
                               library.robots.items() if t.task in spec.tasks
                               for n in library.instances(r)])
            elif t.robot == kind and kind in everyone:  # a type, not one robot: each of them
                groups.append([Task(n, t.task, dict(t.params)) for n in library.instances(kind)])
            else:
                groups.append([t])
    parallel = (PARALLEL_WORDS & set(tokens) or
                any(_has_phrase(tokens, p) for p in PARALLEL_PHRASES) or
                ("both" in tokens and "and" in tokens and not everyone)) and \
        not SEQUENCE_WORDS & set(tokens)
    out: list[Task] = []
    last: dict[str, int] = {}  # robot -> index of its latest task
    previous: list[int] = []  # indices of the group before
    for group in groups:
        indices = []
        for t in group:
            after: tuple[int, ...] | None
            if parallel:  # each robot's own order; the robots at once
                after = (last[t.robot],) if t.robot in last else ()
            elif len(groups) == len(tasks) and len(group) == 1 and not everyone:
                after = None  # a plain sequence: as ever
            else:
                after = tuple(previous)
            last[t.robot] = len(out)
            indices.append(len(out))
            out.append(Task(t.robot, t.task, t.params, after))
        previous = indices
    if all(t.after is None or t.after == ((i - 1,) if i else ()) for i, t in enumerate(out)):
        out = [Task(t.robot, t.task, t.params) for t in out]  # nothing runs in parallel
    return out


def _parallel_cue(tokens: list[str]) -> bool:
    return bool(PARALLEL_WORDS & set(tokens)) or any(_has_phrase(tokens, p)
                                                     for p in PARALLEL_PHRASES)


def _plain(tasks: list[Task]) -> list[tuple[str, str, dict]]:
    return [(t.robot, t.task, t.params) for t in tasks]


def fleet_plan(tasks: list[Task], tokens: list[str], library: CompetencyLibrary,
               parse_step: StepParser) -> list[Task]:
    """``tasks`` (the whole command's, in order) with the ``after`` that the fleet phrases of
    ``tokens`` say, steps mixed with parallel cues included (see the module docstring)."""
    whole = fleet_tasks(tasks, tokens, library)
    steps = split_strong(tokens)
    if len(steps) < 2 or not any(_parallel_cue(s) for s in steps) or \
            any(SEQUENCE_WORDS & set(s) for s in steps):
        return whole  # one step, no parallel cue, or a subordinate clause in a step
    out: list[Task] = []
    sinks: tuple[int, ...] = ()  # the tasks of the step before that nothing there waits for
    done: list[Task] = []
    try:
        for step in steps:
            part = fleet_tasks(parse_step(step, done), step, library)
            done += [Task(t.robot, t.task, t.params) for t in part]
            base, waited = len(out), set()
            for i, t in enumerate(part):
                inside = t.after if t.after is not None else ((i - 1,) if i else ())
                waited |= set(inside)
                after = tuple(base + j for j in inside) if inside else sinks
                out.append(Task(t.robot, t.task, t.params, after))
            sinks = tuple(base + i for i in range(len(part)) if i not in waited)
    except RefusalError:  # a step that means nothing alone: the command stays one sequence
        return whole
    if _plain(out) != _plain(whole):  # the steps alone read otherwise: keep the whole reading
        return whole
    if all(t.after == ((i - 1,) if i else ()) for i, t in enumerate(out)):
        return whole  # nothing runs in parallel after all
    return out
