"""The audit log: why did the drone move? One JSON object per line, one file per session.

Every command (typed, spoken, sent over the web), every raw reply of the language backend, every
plan or refusal, every task's start and result, every override (stop / hold / land), every manual
command and action, appended as it happens to ``audit-<start>-<pid>.jsonl`` in the audit
directory: ``$MULTIBOT_AUDIT_DIR``, else ``audit_dir`` in the configuration file
(multibot/core/config.py), else ``$XDG_STATE_HOME/multibot`` or ``~/.local/state/multibot``.

Each line: ``{"t": epoch seconds, "session": id, "seq": n, "kind": ..., ...fields}``, written
with ``ensure_ascii``: a control character or a bidi override in a command is ``\\u202e`` in the
file, never the character itself. A full disk or an unwritable directory disables the log with
one warning on standard error; it never stops the robots.

    jq -c 'select(.robot == "uav" or .kind == "command" or .kind == "plan")' audit-*.jsonl
"""

from __future__ import annotations

import json
import os
import secrets
import sys
import threading
import time
from pathlib import Path
from typing import IO, Any

ENV = "MULTIBOT_AUDIT_DIR"


def audit_dir(configured: str | None = None) -> Path:
    """Where the audit files go: the environment, the configuration, the XDG state home."""
    chosen = os.environ.get(ENV) or configured
    if chosen:
        return Path(chosen).expanduser()
    state = os.environ.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    return Path(state) / "multibot"


def configured_dir() -> str | None:
    """``audit_dir`` of the configuration file, if one is set (a broken file: none)."""
    try:
        from multibot.core.config import load_config

        return load_config().audit_dir
    except Exception:  # noqa: BLE001 - the planner reports a broken config; the log goes on
        return None


class AuditLog:
    """Append-only JSON Lines file of one session; thread-safe; opened on the first record."""

    def __init__(self, directory: str | Path | None = None, *, label: str = "session") -> None:
        self.directory = Path(directory) if directory is not None else audit_dir(
            configured_dir())
        stamp = time.strftime("%Y%m%d-%H%M%S")
        self.session = f"{stamp}-{os.getpid()}-{secrets.token_hex(2)}"
        self.path = self.directory / f"audit-{self.session}.jsonl"
        self.label = label
        self._lock = threading.Lock()
        self._file: IO[str] | None = None
        self._seq = 0
        self._broken = False

    def record(self, kind: str, **fields: Any) -> None:
        """Append one line: ``kind`` and ``fields`` (anything not JSON is written as text)."""
        with self._lock:
            if self._broken:
                return
            self._seq += 1
            line = json.dumps({"t": round(time.time(), 3), "session": self.session,
                               "seq": self._seq, "kind": kind, **fields},
                              ensure_ascii=True, default=str)
            try:
                if self._file is None:
                    self.directory.mkdir(parents=True, exist_ok=True)
                    self._file = self.path.open("a", encoding="ascii", buffering=1)
                self._file.write(line + "\n")
            except (OSError, ValueError) as exc:
                self._broken = True
                print(f"multibot: the audit log is off ({exc})", file=sys.stderr)

    def records(self) -> list[dict[str, Any]]:
        """Every line written so far (for tests and ``jq``-less readers)."""
        with self._lock:
            if self._file is not None:
                self._file.flush()
        if not self.path.exists():
            return []
        return [json.loads(line) for line in self.path.read_text("ascii").splitlines() if line]

    def close(self) -> None:
        with self._lock:
            if self._file is not None:
                self._file.close()
                self._file = None
