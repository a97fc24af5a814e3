"""The compact plan format of the fine-tuned local model, its short prompt and its grammar.

The fine-tuned model (``multibot train llm``) does not read the rule text: it has learned the
mapping from commands to task codes, so its prompt is only the command, and it answers in a
compact form that costs few tokens to generate (a JSON plan is ~20 tokens a task, this ~5):

    uav takeoff; uav searchNum 3; ugv goToNum 3
    uav goToPoint 2 5 z=6          (required parameters in library order, optional ones named)
    none                           (the robots cannot do what the command asks)

A value outside a limit is written as the operator said it ("look for 12" -> ``uav searchNum
12``) and refused by validation with the library's reason, like any backend's reply.
``to_reply`` turns the compact text into the common reply format (``multibot/core/rules.py``);
``compact_grammar`` is its GBNF for llama.cpp, built from the library, with values narrowed to
the command's numbers and robots to those it names, like ``constraints.plan_grammar``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable

from multibot.core.rules import reply_json
from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import RefusalError
from multibot.domain.tasks import Task
from multibot.llm.constraints import MAX_TASKS, _lit, _rule_name, number_rule
from multibot.nlu.parser import SemanticParser, never_task

REFUSAL = "none"
SEPARATOR = "; "
REFUSAL_REASON = ("the command asks for something the robots cannot do (an unknown capability "
                  "or robot, or a ground robot asked to fly)")
PROMPT = "Command: {command}\nPlan:"


def prompt(command: str) -> str:
    """The model's whole prompt for one command (the answer follows after a space)."""
    return PROMPT.format(command=" ".join(command.split()))


_NUMERAL = re.compile(r"-?\d+(?:\.\d+)?")
_STEP_WORDS = frozenset({"then", "finally", "afterwards", "afterward", ";", "lastly"})


_MINUTES = {"min": 60, "mins": 60, "minute": 60, "minutes": 60, "hour": 3600, "hours": 3600,
            "hr": 3600, "hrs": 3600}


def _numeral(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else f"{value:g}"


def durations_in_seconds(tokens: list[str]) -> list[str]:
    """Durations said in minutes or hours written in seconds ("2 minutes" -> "120 seconds",
    "half a minute" -> "30 seconds", "an hour" -> "3600 seconds"): one unit for the model, whose
    answer is in seconds, so it copies a number instead of multiplying one."""
    out: list[str] = []
    i = 0
    while i < len(tokens):
        tok = tokens[i]
        nxt = tokens[i + 1] if i + 1 < len(tokens) else ""
        if _NUMERAL.fullmatch(tok) and nxt in _MINUTES:
            out += [_numeral(float(tok) * _MINUTES[nxt]), "seconds"]
            i += 2
        elif tok == "half" and nxt in ("a", "an") and tokens[i + 2:i + 3] and \
                tokens[i + 2] in _MINUTES:
            out += [_numeral(_MINUTES[tokens[i + 2]] / 2), "seconds"]
            i += 3
        elif tok in ("a", "an") and nxt in _MINUTES and nxt not in ("min", "mins", "hr", "hrs"):
            out += [_numeral(_MINUTES[nxt]), "seconds"]
            i += 2
        else:
            out.append(tok)
            i += 1
    return out


class CommandReader:
    """What the fine-tuned model reads of a command: the parser's normalised tokens with each
    robot written by its own name (``SemanticParser.canonical_tokens``: Chinese to English,
    number words to numerals, typos of domain words corrected, "drone3" as a robot index token,
    "the quadcopter" as "the uav"). The same text in training and at run time, so the model
    learns the command's structure, not its many spellings."""

    def __init__(self, library: CompetencyLibrary) -> None:
        self._parser = SemanticParser(library)  # its normaliser and guard; no classifier loaded
        self._robots = set(library.robots)
        self._last: tuple[str, str] | None = None  # (command, text): one command, read once

    def text(self, command: str) -> str:
        # a command is read by the grammar, the prompt and the checks of one planning call
        last = self._last  # one read: another thread may replace it
        if last is not None and last[0] == command:
            return last[1]
        text = " ".join(durations_in_seconds(self._parser.canonical_tokens(command)))
        self._last = (command, text)
        return text

    @staticmethod
    def numbers(text: str) -> list[float]:
        """The numerals of a model text, in order (a robot index token is not one)."""
        return [float(t) for t in text.split() if _NUMERAL.fullmatch(t)]

    def robots(self, text: str) -> set[str]:
        """The library's robots that a model text names."""
        return {w for w in text.split() if w in self._robots}

    def refusal(self, command: str) -> str | None:
        """Why a command must be refused before any model reads it, else None: the parser's
        refusal rules that need no understanding (the words alone say it: a token it cannot
        read, a vehicle that is not ours, a move relative to the robot; ``SemanticParser.guard``)
        and a verb no robot here does."""
        tokens = self._parser.normalizer.tokens(command)
        try:
            self._parser.guard(command, tokens)
        except RefusalError as exc:
            return exc.reason
        english = self._parser.normalizer.english
        verb = next((t for t in tokens if never_task(t, english)), None)
        if verb:
            return f"no robot here can '{verb}'"
        return None

    @staticmethod
    def least_steps(text: str) -> int:
        """The fewest steps a model text asks for by its sequence words: one, and one more for
        each "then" / "finally" / "afterwards" / ";" ("find 8 then land": two; not "next", as
        in "next to")."""
        tokens = text.split()
        # "; then", ", then", "and then": one boundary
        return 1 + sum(t in _STEP_WORDS and not (i and tokens[i - 1] in _STEP_WORDS)
                       for i, t in enumerate(tokens))




def unused_numbers(text: str, tasks: Iterable[Task]) -> list[float]:
    """The numbers of a model text that no task's value uses (durations are in seconds there:
    ``durations_in_seconds``). A plan that leaves out a number the operator gave has left out
    what it was said for: a clause not read, an altitude dropped."""
    used = {float(v) for t in tasks for v in t.params.values()}
    return [n for n in CommandReader.numbers(text) if n not in used]


def _value(v: float) -> str:
    f = float(v)
    return str(int(f)) if f.is_integer() and abs(f) < 1e15 else repr(f)


def to_compact(tasks: Iterable[dict], library: CompetencyLibrary) -> str:
    """The compact text of task dicts (``{"robot", "task", "params"}``); no task: ``none``."""
    out = []
    for t in tasks:
        spec = library.robots[t["robot"]].tasks[t["task"]]
        params = t.get("params") or {}
        words = [t["robot"], t["task"]]
        for name, pspec in spec.params.items():
            if name not in params:
                continue
            words.append(_value(params[name]) if pspec.required
                         else f"{name}={_value(params[name])}")
        out.append(" ".join(words))
    return SEPARATOR.join(out) if out else REFUSAL


class CompactError(ValueError):
    """The text is not in the compact format (or names what the library lacks)."""


def _number(text: str) -> int | float:
    try:
        v = float(text)
    except ValueError:
        raise CompactError(f"not a number: {text!r}") from None
    if not math.isfinite(v):
        raise CompactError(f"not a finite number: {text!r}")
    return int(v) if v.is_integer() and "." not in text else v


def from_compact(text: str, library: CompetencyLibrary) -> list[Task]:
    """The tasks of a compact text; ``none``: no task; raises CompactError."""
    text = text.strip()
    if text == REFUSAL:
        return []
    tasks = []
    for part in text.split(";"):
        words = part.split()
        if len(words) < 2:
            raise CompactError(f"a task needs a robot and a task: {part.strip()!r}")
        robot = library.robots.get(words[0])
        if robot is None:
            raise CompactError(f"unknown robot {words[0]!r}")
        spec = robot.tasks.get(words[1])
        if spec is None:
            raise CompactError(f"{words[0]} has no task {words[1]!r}")
        required = [n for n, p in spec.params.items() if p.required]
        params: dict[str, int | float] = {}
        positional = [w for w in words[2:] if "=" not in w]
        if len(positional) != len(required):
            raise CompactError(f"{words[1]} takes {len(required)} values, got {len(positional)}")
        params.update(zip(required, (_number(w) for w in positional), strict=True))
        for w in words[2:]:
            if "=" in w:
                name, _, value = w.partition("=")
                if name not in spec.params or spec.params[name].required or name in params:
                    raise CompactError(f"{words[1]} has no optional parameter {name!r}")
                params[name] = _number(value)
        tasks.append(Task(words[0], words[1], params))
    return tasks


def to_reply(text: str, library: CompetencyLibrary) -> str:
    """The common reply format for a compact text (a refusal with the reason for ``none``)."""
    tasks = from_compact(text, library)
    return reply_json(tasks) if tasks else reply_json((), REFUSAL_REASON)


def compact_grammar(library: CompetencyLibrary, *, numbers: Iterable[float] | None = None,
                    robots: Iterable[str] | None = None, max_tasks: int = MAX_TASKS,
                    min_tasks: int = 1) -> str:
    """GBNF of a compact reply (root rule ``root``): ``none`` or 1..``max_tasks`` tasks of
    the library; with ``numbers``, values only from them; with ``robots``, only those; with
    ``min_tasks`` > 1, at least that many tasks and no ``none``."""
    keep = None if robots is None else set(robots)
    nums = None if numbers is None else list(numbers)
    rules: dict[str, str] = {}
    task_alts = []
    for rname, robot in library.robots.items():
        if keep is not None and rname not in keep:
            continue
        for tname, task in robot.tasks.items():
            body = [_lit(f"{rname} {tname}")]
            ok = True
            for pname, pspec in task.params.items():
                value = number_rule(pspec, nums)
                if value is None:
                    if pspec.required:
                        ok = False
                    continue
                vr = _rule_name("c", rname, tname, pname)
                rules[vr] = value
                body.append(f'" " {vr}' if pspec.required else f'(" {pname}=" {vr})?')
            if ok:
                tr = _rule_name("ct", rname, tname)
                rules[tr] = " ".join(body)
                task_alts.append(tr)
    # the answer follows "Plan:" after one space (how the model was trained)
    head = {"root": f'" " {_lit(REFUSAL)}'}
    if task_alts:
        more = f"({_lit(SEPARATOR)} task){{{min_tasks - 1},{max_tasks - 1}}}"
        plan = f"task {more}" if min_tasks > 1 else f"({_lit(REFUSAL)} | task {more})"
        head = {"root": f'" " {plan}',
                "task": " | ".join(task_alts)}
    return "\n".join(f"{n} ::= {b}" for n, b in {**head, **rules}.items()) + "\n"
