"""The ``tuned`` language backend: the semantic parser of this package behind ``LLMBackend``.

It reads the operator's command from the planner's chat (the last user turn that is not a
repair turn), parses it (``multibot.nlu.parser``: deterministic normalisation, slots and
segmentation around a learned MiniLM clause classifier), checks the result against the
competency library itself (so a value outside a limit becomes a refusal with the library's
reason) and answers in the common reply format. The planner validates it again, like any
backend's reply. Optional ``fallback``: the name of another backend that gets the command when
a piece of it is not understood with at least ``min_confidence`` (off by default: measured, the
parser is right on most of the pieces it is unsure of, and the packaged small LLM is right on
40-50 % of all commands, see docs/nlu.md).
"""

from __future__ import annotations

import json
from typing import Any, ClassVar

from multibot.core.rules import operator_command, reply_json
from multibot.core.validate import validate_tasks
from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import RefusalError
from multibot.domain.language import LLMBackend, Message, make_backend
from multibot.domain.tasks import Task
from multibot.nlu.intent import ClauseClassifier
from multibot.nlu.parser import SemanticParser


class TunedBackend(LLMBackend):
    """Semantic parser (MiniLM clause classifier + deterministic slots and resolution)."""

    name: ClassVar[str] = "tuned"

    def __init__(self, library: CompetencyLibrary, *, classifier_path: str | None = None,
                 min_confidence: float = 0.0, fallback: str | None = None,
                 **options: Any) -> None:
        super().__init__(library)
        classifier = ClauseClassifier.load(classifier_path)
        self.parser = SemanticParser(library, classifier, min_confidence=min_confidence)
        self.parser.classify([])  # nothing to do, but fails early if the artefact is broken
        classifier.encoder.encode(["warm up"])
        self._fallback_name = fallback
        self._fallback: LLMBackend | None = None
        self._options = options

    def reply_for(self, command: str, context: list[Task] | None = None) -> str:
        """The reply text for one command (what ``complete`` returns); ``context``: the
        previous plan of the conversation."""
        try:
            tasks = validate_tasks(self.parser.parse(command, context), self.library)
        except RefusalError as exc:
            return reply_json((), exc.reason)
        return reply_json(tasks)

    def complete(self, messages: list[Message]) -> str:
        command = operator_command(messages)
        if self._fallback_name and self._needs_fallback(command):
            if self._fallback is None:
                self._fallback = make_backend(self._fallback_name, self.library, **self._options)
            return self._fallback.complete(messages)
        return self.reply_for(command, previous_plan(messages))

    def _needs_fallback(self, command: str) -> bool:
        pieces = self.parser.pieces(command)
        self.parser.classify(pieces)
        return any(p.prob < self.parser.min_confidence for p in pieces)

    def close(self) -> None:
        if self._fallback is not None:
            self._fallback.close()


def previous_plan(messages: list[Message]) -> list[Task]:
    """The tasks of the last accepted reply in the conversation (the planner's memory turns)."""
    for m in reversed(messages[:-1]):
        if m.role != "assistant":
            continue
        try:
            data = json.loads(m.content)
            tasks = [Task.from_dict(t) for t in data.get("tasks") or []]
        except (ValueError, TypeError, KeyError, AttributeError):
            continue
        if tasks:
            return tasks
    return []


class StrictBackend(TunedBackend):
    """The same parser, refusing a command with a piece classified below 0.5 (for the bench)."""

    name: ClassVar[str] = "tuned-strict"

    def __init__(self, library: CompetencyLibrary, **options: Any) -> None:
        options.setdefault("min_confidence", 0.5)
        super().__init__(library, **options)


class KeywordBackend(TunedBackend):
    """Ablation: the same pipeline with keyword rules instead of the learned classifier."""

    name: ClassVar[str] = "tuned-keywords"

    def __init__(self, library: CompetencyLibrary, **options: Any) -> None:
        LLMBackend.__init__(self, library)
        from multibot.nlu.keywords import KeywordClassifier

        self.parser = SemanticParser(library, KeywordClassifier())  # type: ignore[arg-type]
        self._fallback_name = None
        self._fallback = None
        self._options = options
