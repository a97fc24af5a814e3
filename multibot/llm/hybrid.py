"""The ``hybrid`` backend: the semantic parser first, the fine-tuned local model where the parser
does not understand a command or is unsure of it, and agreement between them as a check.

- The parser (``tuned``) reads the command. Confident (every piece classified with at least
  ``min_confidence``) and with a plan: its plan, the model is not asked.
- The parser refuses because of what the command *says* (a token it cannot read, a robot that
  is not ours, a ground robot asked to fly, a value outside a limit, a skill no robot has): the
  refusal stands, the model is not asked, so nothing the guards stop can move a robot.
- The parser refuses because it did not understand (``not understood: ...``, ``no task the
  robots know``): the model's plan, when it has one that passes validation (``on_unread``:
  ``llm``), else the parser's refusal.
- The parser has a plan but is unsure: the model is asked; the same plan: accepted; different:
  ``on_disagree`` decides (``parser``: the parser's plan, ``llm``: the model's, ``refuse``).
"""

from __future__ import annotations

import json
from typing import Any, ClassVar

from multibot.core.rules import operator_command, reply_json
from multibot.core.validate import validate_tasks
from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import RefusalError
from multibot.domain.language import LLMBackend, Message
from multibot.llm.local import LocalBackend
from multibot.nlu.backend import TunedBackend, previous_plan

# refusals of the parser that say it did not understand (the model may): every other refusal
# comes from what the command holds and stands
UNREAD_REASONS = ("not understood:", "the command asks for no task the robots know")


def _tasks(reply: str) -> list[dict]:
    return list(json.loads(reply).get("tasks") or [])


class HybridBackend(LLMBackend):
    """Parser first, the fine-tuned local model as the second reader."""

    name: ClassVar[str] = "hybrid"

    def __init__(self, library: CompetencyLibrary, *, min_confidence: float = 0.5,
                 on_disagree: str = "parser", on_unread: str = "llm",
                 local: LLMBackend | None = None, **options: Any) -> None:
        super().__init__(library)
        if on_disagree not in ("parser", "llm", "refuse") or on_unread not in ("llm", "refuse"):
            raise ValueError("on_disagree: parser, llm or refuse; on_unread: llm or refuse")
        self.tuned = TunedBackend(library)
        self.min_confidence = float(min_confidence)
        self.on_disagree, self.on_unread = on_disagree, on_unread
        self.local = local if local is not None else LocalBackend(library, **options)
        self.asked = 0  # commands the model was asked about (for the bench)

    def _unsure(self, command: str) -> bool:
        parser = self.tuned.parser
        pieces = parser.pieces(command)
        parser.classify(pieces)
        return any(p.prob < self.min_confidence for p in pieces)

    def _model(self, messages: list[Message]) -> str:
        self.asked += 1
        return self.local.complete(messages)

    def complete(self, messages: list[Message]) -> str:
        command = operator_command(messages)
        parser = self.tuned.parser
        try:
            own = list(validate_tasks(parser.parse(command, previous_plan(messages)),
                                      self.library))
        except RefusalError as exc:
            if self.on_unread == "refuse" or not exc.reason.startswith(UNREAD_REASONS):
                return reply_json((), exc.reason)
            reply = self._model(messages)
            return reply if _tasks(reply) else reply_json((), exc.reason)
        mine = reply_json(own)
        try:
            unsure = self._unsure(command)
        except RefusalError:
            unsure = True
        if not unsure:
            return mine
        reply = self._model(messages)
        if _tasks(reply) == _tasks(mine) or self.on_disagree == "parser":
            return mine
        if self.on_disagree == "llm":
            return reply
        return reply_json((), "the parser and the local model read the command differently")

    def close(self) -> None:
        self.tuned.close()
        self.local.close()
