"""A scripted backend for unit tests only: replies come from a list or a function.

Registered like a real backend (STYLE.md §10), so that tests drive the planner through the same
registry as ``local`` or ``openai``. It records every chat it was sent in ``calls``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import LLMError
from multibot.domain.language import LLMBackend, Message


class ScriptedBackend(LLMBackend):
    """Answers with ``replies`` in turn (an exception in the list is raised), or ``respond``."""

    name = "scripted"

    def __init__(self, library: CompetencyLibrary, *, replies: Iterable[str | Exception] = (),
                 respond: Callable[[list[Message]], str] | None = None, **options: Any) -> None:
        super().__init__(library)
        self.replies = list(replies)
        self.respond = respond
        self.calls: list[list[Message]] = []

    def complete(self, messages: list[Message]) -> str:
        self.calls.append(list(messages))
        if self.respond is not None:
            return self.respond(messages)
        if not self.replies:
            raise LLMError("the scripted backend has no reply left")
        reply = self.replies.pop(0)
        if isinstance(reply, Exception):
            raise reply
        return reply
