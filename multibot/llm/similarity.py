"""The ``similarity`` backend: the paper's BERT baseline ("MultiBotBERT", §3.1, Figure 10).

Sentence-embedding similarity (all-MiniLM-L6-v2, ``multibot.nlu.encoder.SentenceEncoder``,
offline) between the command and the competency library's examples, then slot filling:

1. the command is split into clauses at sequence words ("and then", "then", "after that",
   ";" ...), one clause per step;
2. each clause is matched to the most similar library example (cosine of L2-normalised
   embeddings; an example with one clause per task is indexed clause by clause); the
   example's task list is the template of that step. Under ``threshold`` the
   clause matches nothing and the reply is a refusal;
3. a robot named in the clause (by name or alias) replaces the template's robot in a
   single-robot template, so that "the car flies to 5 m" becomes ``ugv.takeoff`` and validation
   refuses it ("cannot fly") instead of the UAV taking off;
4. numbers of the clause (digits, or number words one..twenty, "minus") fill the template's
   parameters in order; a parameter with nothing left to fill is dropped if optional, and the
   reply is a refusal if it is required.

It writes the common reply format (``multibot/core/rules.py``): the Clue Core parses and validates
its replies like any model's.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

from multibot.core.rules import operator_command, reply_json
from multibot.domain.competency import CompetencyLibrary
from multibot.domain.language import LLMBackend, Message
from multibot.domain.tasks import ParamValue, Task

_WORDS = {w: i for i, w in enumerate(
    "zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen "
    "fifteen sixteen seventeen eighteen nineteen twenty".split())}
_NUMBER = re.compile(r"(?<![\w.])(?:(minus|negative)\s+)?([-+]?\d+(?:\.\d+)?(?![\d.]\d)|(?:"
                     + "|".join(sorted(_WORDS, key=len, reverse=True)) + r")\b)",
                     re.IGNORECASE)  # digits may carry a unit ("5m"); words are whole words
_SPLIT = re.compile(r"\s*(?:;|,?\s*\band then\b|,?\s*\bthen\b|,?\s*\bafter that\b|"
                    r",?\s*\bafterwards\b|,?\s*\bnext\b|,?\s*\bfinally\b)\s*", re.IGNORECASE)


def extract_numbers(text: str) -> list[float | int]:
    """The numbers of ``text`` in order: digits (signed, decimal) and number words."""
    out: list[float | int] = []
    for match in _NUMBER.finditer(text):
        sign, token = match.group(1), match.group(2)
        word = _WORDS.get(token.lower())
        value: float | int = word if word is not None else (
            float(token) if "." in token else int(token))
        out.append(-value if sign else value)
    return out


def mentioned_robots(text: str, library: CompetencyLibrary) -> set[str]:
    """The robots that ``text`` names, by name or alias (whole words, a plural "s" allowed)."""
    words = text.lower()
    return {rname for rname, robot in library.robots.items()
            if any(re.search(rf"\b{re.escape(a.lower())}s?\b", words)
                   for a in {rname, *robot.aliases})}


def split_clauses(command: str) -> list[str]:
    parts = [p.strip(" ,.") for p in _SPLIT.split(command)]
    return [p for p in parts if p]


class SimilarityBackend(LLMBackend):
    """Nearest library example + slot filling (no generation at all)."""

    name = "similarity"

    def __init__(self, library: CompetencyLibrary, *, threshold: float = 0.3,
                 encoder: Any = None, **options: Any) -> None:
        super().__init__(library)
        if encoder is None:
            from multibot.nlu.encoder import SentenceEncoder

            encoder = SentenceEncoder()
        self.encoder = encoder
        self.threshold = float(threshold)
        self.templates: list[tuple[str, list[Task]]] = []
        for ex in library.examples():
            tasks = [Task(c.robot, c.task, dict(c.params)) for c in ex.tasks]
            clauses = split_clauses(ex.command)
            if len(clauses) == len(tasks) > 1:  # one step per clause: index the steps
                self.templates += [(c, [t]) for c, t in zip(clauses, tasks, strict=True)]
            else:
                self.templates.append((ex.command, tasks))
        for rname, robot in library.robots.items():  # task descriptions as extra templates
            for tname, spec in robot.tasks.items():
                example: dict[str, ParamValue] = {p: 0 for p, s in spec.params.items()
                                                  if s.required}
                self.templates.append((f"{rname} {spec.description}",
                                       [Task(rname, tname, example)]))
        self._index = np.asarray(self.encoder.encode([t[0] for t in self.templates]))

    def mentioned_robot(self, clause: str) -> str | None:
        """The robot named in ``clause`` (by name or alias), if exactly one is."""
        found = mentioned_robots(clause, self.library)
        return found.pop() if len(found) == 1 else None

    def fill(self, clause: str, template: list[Task]) -> list[Task]:
        """The template's tasks with the clause's robot and numbers; raises ValueError."""
        robot = self.mentioned_robot(clause)
        single_robot = len({t.robot for t in template}) == 1
        numbers = extract_numbers(clause)
        out = []
        for task in template:
            name = robot if robot and single_robot else task.robot
            spec = self.library.task_spec(task.robot, task.task)
            params: dict[str, Any] = {}
            for pname, pspec in (spec.params.items() if spec else ()):
                if pname not in task.params and not pspec.required:
                    continue
                if numbers:
                    params[pname] = numbers.pop(0)
                elif pspec.required:
                    raise ValueError(f"no value for {pname} of {name}.{task.task} in {clause!r}")
            out.append(Task(name, task.task, params))
        return out

    def plan_text(self, command: str) -> str:
        clauses = split_clauses(command)
        if not clauses:
            return reply_json((), "empty command")
        sims = np.asarray(self.encoder.encode(clauses)) @ self._index.T
        tasks: list[Task] = []
        for clause, row in zip(clauses, sims, strict=True):
            best = int(np.argmax(row))
            if row[best] < self.threshold:
                return reply_json((), f"no capability of the robots matches {clause!r}")
            try:
                tasks += self.fill(clause, self.templates[best][1])
            except ValueError as exc:
                return reply_json((), str(exc))
        return reply_json(tasks)

    def complete(self, messages: list[Message]) -> str:
        return self.plan_text(operator_command(messages))
