"""Human-study trials (paper §3.2, Table 2): a timer per trial and a two-score questionnaire.

The paper's three conditions are ``participant`` (Participant Control: the operator flies the UAV
and drives the UGV by hand), ``mix`` (Mix Control: MultiBotGPT flies the UAV from a typed
command, the operator drives the UGV) and ``multibotgpt`` (MultiBotGPT Control: typed commands
only). Each trial records its completion time; afterwards the participant scores
self-evaluation performance and mental and physical consumption, each 0-10. One JSON object per
trial is appended to the results file (JSON Lines).
"""

from __future__ import annotations

import json
import threading
import time
from dataclasses import asdict, dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from multibot.domain.errors import RefusalError

CONDITIONS = ("participant", "mix", "multibotgpt")
CONDITION_NAMES = {"participant": "Participant Control", "mix": "Mix Control",
                   "multibotgpt": "MultiBotGPT Control"}
SCORE_MIN, SCORE_MAX = 0, 10


@dataclass
class Trial:
    trial: int
    condition: str
    target: int | None  # the digit to find and reach, where the trial has one
    seed: int
    started: str  # ISO 8601, UTC
    participant: str = ""
    completion_s: float | None = None  # [s] wall clock from start to finish
    sim_s: float | None = None  # [s] simulator time from start to finish
    success: bool | None = None
    reason: str = ""
    self_evaluation: int | None = None  # Table 2, score 1: 0-10
    consumption: int | None = None  # Table 2, score 2: 0-10
    _t0: float = 0.0
    _sim0: float | None = None

    def to_dict(self) -> dict[str, Any]:
        return {k: v for k, v in asdict(self).items() if not k.startswith("_")}


def check_score(name: str, value: Any) -> int:
    """A questionnaire score as an int in 0-10, or a refusal that names the field."""
    if isinstance(value, bool) or not isinstance(value, int | float) or value != int(value):
        raise RefusalError(f"{name} must be a whole number from {SCORE_MIN} to {SCORE_MAX}")
    if not SCORE_MIN <= int(value) <= SCORE_MAX:
        raise RefusalError(f"{name} must be from {SCORE_MIN} to {SCORE_MAX}, not {value}")
    return int(value)


class TrialRecorder:
    """One trial at a time: ``start`` -> ``finish`` -> ``answer`` (writes the record)."""

    def __init__(self, results_path: str | Path, *, seed: int = 0) -> None:
        self.path = Path(results_path)
        self.seed = seed
        self._lock = threading.Lock()
        self._count = 0
        self.current: Trial | None = None  # running, or finished and awaiting its answers

    def start(self, condition: str, *, target: int | None = None, participant: str = "",
              sim_time: float | None = None) -> Trial:
        if condition not in CONDITIONS:
            raise RefusalError(f"unknown condition {condition!r}: one of {', '.join(CONDITIONS)}")
        with self._lock:
            if self.current is not None and self.current.success is None:
                raise RefusalError(f"trial {self.current.trial} is still running: finish it first")
            if self.current is not None:  # finished but never answered: keep its time anyway
                self._write(self.current)
            self._count += 1
            started = datetime.now(UTC).isoformat(timespec="seconds")
            self.current = Trial(self._count, condition, target, self.seed, started,
                                 participant=participant[:80], _t0=time.monotonic(),
                                 _sim0=sim_time)
            return self.current

    def finish(self, success: bool, *, reason: str = "", sim_time: float | None = None) -> Trial:
        with self._lock:
            trial = self.current
            if trial is None or trial.success is not None:
                raise RefusalError("no trial is running")
            trial.completion_s = round(time.monotonic() - trial._t0, 2)
            if sim_time is not None and trial._sim0 is not None:
                trial.sim_s = round(sim_time - trial._sim0, 2)
            trial.success = bool(success)
            trial.reason = reason
            return trial

    def answer(self, self_evaluation: Any, consumption: Any) -> Trial:
        """Record the questionnaire (Table 2) for the finished trial and write it out."""
        perf = check_score("self_evaluation", self_evaluation)
        cons = check_score("consumption", consumption)
        with self._lock:
            trial = self.current
            if trial is None or trial.success is None:
                raise RefusalError("no finished trial to score: start and finish one first")
            trial.self_evaluation, trial.consumption = perf, cons
            self._write(trial)
            self.current = None
            return trial

    @property
    def count(self) -> int:
        """Trials started in this session."""
        return self._count

    def elapsed(self) -> float | None:
        """[s] since the running trial started, or its completion time once finished."""
        trial = self.current
        if trial is None:
            return None
        if trial.completion_s is not None:
            return trial.completion_s
        return time.monotonic() - trial._t0

    def close(self) -> None:
        """Write a finished but unanswered trial, so its completion time is not lost."""
        with self._lock:
            if self.current is not None and self.current.success is not None:
                self._write(self.current)
            self.current = None

    def records(self) -> list[dict[str, Any]]:
        if not self.path.exists():
            return []
        lines = self.path.read_text(encoding="utf-8").splitlines()
        return [json.loads(line) for line in lines if line.strip()]

    def _write(self, trial: Trial) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open("a", encoding="utf-8") as fh:
            fh.write(json.dumps(trial.to_dict()) + "\n")
