"""One interface for every language backend, and a registry by name (STYLE.md §3).

A backend turns a chat (system rule text + the operator's command, and any repair turns) into
the model's raw reply text. Everything after that -- preprocessing, task split, validation --
is the Clue Core's job (multibot/core), the same for every backend.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, ClassVar, Literal

from multibot.core.competency import CompetencyLibrary


@dataclass(frozen=True)
class Message:
    role: Literal["system", "user", "assistant"]
    content: str


class LLMBackend(ABC):
    """Base type of the language backends. Subclasses register under ``name``."""

    name: ClassVar[str]
    registry: ClassVar[dict[str, type[LLMBackend]]] = {}

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        name = cls.__dict__.get("name")
        if name is None:  # an abstract intermediate class
            return
        if name in LLMBackend.registry:
            raise TypeError(f"backend name {name!r} is taken by {LLMBackend.registry[name]}")
        LLMBackend.registry[name] = cls

    def __init__(self, library: CompetencyLibrary, **options: Any) -> None:
        self.library = library

    @abstractmethod
    def complete(self, messages: list[Message]) -> str:
        """The model's raw reply to ``messages``. Raises ``LLMError`` on failure."""

    def close(self) -> None:
        """Release what the backend holds (a model, a connection)."""
