"""The mission log: a bounded, thread-safe, sequence-numbered list of operator messages.

Every producer (planner, dispatcher, manual control, trial timer) appends here; every consumer
(the console, the dashboard's WebSocket) reads what came after the last sequence number it saw,
so nobody misses a message and nobody blocks a producer. Control characters and bidi overrides in
a message (a command as typed, a model's words) are escaped on the way in (multibot/textsafe.py),
and every event also goes to the ``sink`` (the session's audit log). The messages follow the paper's
terminal output (Table 1): "Obtained the task, executing.",
"Searching for target with coordinates (x, y)".
"""

from __future__ import annotations

import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any, Literal

from multibot.domain.textsafe import escape_controls

Level = Literal["info", "success", "warning", "error"]
LEVELS: tuple[str, ...] = ("info", "success", "warning", "error")


@dataclass(frozen=True)
class Event:
    """One line of the mission log."""

    seq: int
    time: float  # [s] wall clock (epoch)
    kind: str  # command, plan, queued, refused, task, progress, result, done, stop, manual, trial
    level: Level
    text: str
    sim_time: float | None = None  # [s] simulator clock, where known
    data: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


class EventLog:
    """Append-only log, bounded to the last ``capacity`` events; readers poll or wait by seq."""

    def __init__(self, capacity: int = 2000,
                 sink: Callable[[Event], None] | None = None) -> None:
        self.sink = sink
        self._events: deque[Event] = deque(maxlen=capacity)
        self._seq = 0
        self._cond = threading.Condition()

    def append(self, kind: str, text: str, *, level: Level = "info",
               sim_time: float | None = None, **data: Any) -> Event:
        if level not in LEVELS:
            raise ValueError(f"unknown level {level!r}: one of {LEVELS}")
        text = escape_controls(text)
        data = {k: escape_controls(v) if isinstance(v, str) else v for k, v in data.items()}
        with self._cond:
            self._seq += 1
            event = Event(self._seq, time.time(), kind, level, text, sim_time, data)
            self._events.append(event)
            self._cond.notify_all()
        if self.sink is not None:
            self.sink(event)
        return event

    @property
    def last_seq(self) -> int:
        with self._cond:
            return self._seq

    def since(self, seq: int = 0, limit: int | None = None) -> list[Event]:
        """Events with a sequence number above ``seq``, oldest first (at most ``limit``)."""
        with self._cond:
            out = [e for e in self._events if e.seq > seq]
        return out[:limit] if limit is not None else out

    def wait(self, seq: int, timeout: float) -> list[Event]:
        """Block until an event after ``seq`` exists or ``timeout`` [s] passes; return them."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while self._seq <= seq:
                left = deadline - time.monotonic()
                if left <= 0:
                    return []
                self._cond.wait(left)
        return self.since(seq)

    def find(self, kind: str, after: int = 0) -> list[Event]:
        return [e for e in self.since(after) if e.kind == kind]
