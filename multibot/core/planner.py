"""The planner: command -> rule text + LLM -> preprocessing -> task split -> validation -> Plan.

Paper Equations 1-3 (OriMission = LLM(Command); ProMission = Preprocessing(OriMission);
CodeMission = TaskSplit(ProMission)), with validation against the competency library after
them and a bounded repair: when the reply cannot be read or does not validate, the reason goes
back to the model as a new user turn, at most ``repair_attempts`` times, before the refusal
stands. A refusal by the model itself (``{"tasks": [], "error": ...}``) stands at once, and so
does a value outside a limit (``LimitError``: a digit outside 1-9, a point outside the arena,
an altitude over the ceiling, a ground robot asked to fly), which is what the operator asked
for: repairing it would be a guess that moves a robot.

Conversation memory (the paper's continuous Q&A): the last ``memory_turns`` commands and the
accepted replies (in canonical form) are sent along with the next command; ``reset()`` clears
them. ``plan`` never raises for bad input or a broken backend: the Plan carries the reason.
"""

from __future__ import annotations

import threading
from collections import deque
from typing import Any

from multibot.core.config import Config, load_config
from multibot.core.parse import ModelRefusal, parse_reply
from multibot.core.preprocess import normalize_punctuation
from multibot.core.rules import repair_message, reply_json, rule_text
from multibot.core.validate import LimitError, validate_tasks
from multibot.domain.competency import CompetencyLibrary, default_library
from multibot.domain.errors import MultibotError, ParseError, RefusalError
from multibot.domain.language import LLMBackend, Message, make_backend
from multibot.domain.tasks import Plan, Task

MAX_COMMAND_CHARS = 2000


class Planner:
    """Turns operator commands into validated plans with one language backend."""

    def __init__(self, library: CompetencyLibrary, backend: LLMBackend, *,
                 repair_attempts: int = 2, memory_turns: int = 4,
                 system_text: str | None = None) -> None:
        self.library = library
        self.backend = backend
        self.repair_attempts = max(0, int(repair_attempts))
        self.memory_turns = max(0, int(memory_turns))
        self.system_text = system_text if system_text is not None else rule_text(library)
        self._memory: deque[tuple[str, str]] = deque(maxlen=self.memory_turns or None)
        self.last_replies: list[str] = []  # the raw replies of the last ``plan`` call
        self._lock = threading.RLock()  # one command at a time (console and web share one)

    def reset(self) -> None:
        """Forget the conversation (the console's new session)."""
        with self._lock:
            self._memory.clear()

    def messages(self, command: str) -> list[Message]:
        """The chat for ``command``: rule text, remembered turns, the command."""
        out = [Message("system", self.system_text)]
        if self.memory_turns:
            for past, reply in self._memory:
                out += [Message("user", past), Message("assistant", reply)]
        out.append(Message("user", command))
        return out

    def _ask(self, messages: list[Message]) -> str:
        reply = self.backend.complete(messages)
        if not isinstance(reply, str):
            raise ParseError(f"the backend returned {type(reply).__name__}, not text")
        self.last_replies.append(reply)
        return reply

    def _interpret(self, reply: str) -> tuple[Task, ...]:
        return validate_tasks(parse_reply(reply), self.library)

    def plan(self, command: str) -> Plan:
        """The validated plan for ``command``, or a Plan with ``error`` and no tasks."""
        with self._lock:
            return self._plan_locked(command)

    def _plan_locked(self, command: str) -> Plan:
        self.last_replies = []
        if not isinstance(command, str) or not command.strip():
            return Plan(error="empty command")
        command = " ".join(normalize_punctuation(command).split())  # full-width, CJK marks
        if len(command) > MAX_COMMAND_CHARS:
            return Plan(error=f"the command is longer than {MAX_COMMAND_CHARS} characters")
        messages = self.messages(command)
        try:
            plan = self._plan(messages)
        except MultibotError as exc:  # the backend failed (LLMError), or a config problem
            return Plan(error=f"language backend failed: {exc}")
        except Exception as exc:  # noqa: BLE001 - the contract: plan() never raises
            return Plan(error=f"language backend failed: {type(exc).__name__}: {exc}")
        if self.memory_turns:
            self._memory.append((command, reply_json(plan.tasks, plan.error)))
        return plan

    def _plan(self, messages: list[Message]) -> Plan:
        reason = ""
        for attempt in range(self.repair_attempts + 1):
            reply = self._ask(messages)
            try:
                return Plan(tasks=self._interpret(reply))
            except (ModelRefusal, LimitError) as exc:
                return Plan(error=exc.reason)
            except RefusalError as exc:  # ParseError, ValidationError: worth a repair turn
                reason = exc.reason
            if attempt < self.repair_attempts:
                messages = [*messages, Message("assistant", reply), repair_message(reason)]
        return Plan(error=reason)

    def close(self) -> None:
        self.backend.close()


def make_planner(backend: str | None = None, library: CompetencyLibrary | None = None, *,
                 config: Config | None = None, repair_attempts: int | None = None,
                 memory_turns: int | None = None, **options: Any) -> Planner:
    """A planner with the named backend (default: the configuration's, see ``core/config.py``).

    ``repair_attempts`` and ``memory_turns`` override the configuration's ``planner`` section;
    ``options`` go to the backend's constructor, over those of the configuration. Raises
    ``ConfigError`` for an unknown backend or a bad configuration, ``LLMError`` when the
    backend cannot start (e.g. its model file is missing).
    """
    config = config or load_config()
    library = library or default_library()
    name = backend or config.backend
    opts = {**config.backend_options(name), **options}
    llm = make_backend(name, library, **opts)
    return Planner(
        library, llm,
        repair_attempts=config.planner.repair_attempts if repair_attempts is None
        else repair_attempts,
        memory_turns=config.planner.memory_turns if memory_turns is None else memory_turns)
