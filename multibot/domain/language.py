"""One interface for every language backend, and a registry by name (STYLE.md §3).

A backend turns a chat (system rule text + the operator's command, and any repair turns) into
the model's raw reply text. Everything after that -- preprocessing, task split, validation --
is the Clue Core's job (multibot/core), the same for every backend.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, ClassVar, Literal

from multibot.domain.competency import CompetencyLibrary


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

    def close(self) -> None:  # noqa: B027 - optional hook, a no-op by default
        """Release what the backend holds (a model, a connection)."""


# --------------------------------------------------------------------------- lookup by name
# Built-in backends live in their own modules, imported only when asked for (the ``openai`` SDK
# and llama.cpp stay off the import path of anything that does not use them, STYLE.md §7).
BUILTIN_MODULES: dict[str, str] = {
    "local": "multibot.llm.local",
    "openai": "multibot.llm.openai_chat",
    "similarity": "multibot.llm.similarity",
    "scripted": "multibot.llm.scripted",
    "hybrid": "multibot.llm.hybrid",
}
# Modules of other areas that register backends of their own when imported, if present.
EXTRA_MODULES: tuple[str, ...] = ("multibot.nlu.backend",)


def _import_optional(module: str) -> None:
    import importlib

    try:
        importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name is None or not module.startswith(exc.name):
            raise  # the module exists but one of its own imports is missing


def backend_names() -> list[str]:
    """Every backend name that ``make_backend`` accepts."""
    for module in EXTRA_MODULES:
        _import_optional(module)
    return sorted(set(BUILTIN_MODULES) | set(LLMBackend.registry))


def make_backend(name: str, library: CompetencyLibrary, **options: Any) -> LLMBackend:
    """The backend registered under ``name``, built for ``library`` with ``options``.

    Raises ``ConfigError`` (with a "did you mean" hint) for an unknown name.
    """
    import difflib
    import importlib

    from multibot.domain.errors import ConfigError

    if name not in LLMBackend.registry:
        if name in BUILTIN_MODULES:
            importlib.import_module(BUILTIN_MODULES[name])
        else:
            for module in EXTRA_MODULES:
                _import_optional(module)
    cls = LLMBackend.registry.get(name)
    if cls is None:
        names = backend_names()
        close = difflib.get_close_matches(name, names, n=1, cutoff=0.5)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ConfigError(f"unknown language backend {name!r}{hint}; known: {', '.join(names)}")
    return cls(library, **options)
