"""Dispatch: the Clue Core's half that drives the robots (paper §2.2.1, Figure 5).

A plan's tasks run in order; each waits for its completion flag (the handler returning) and
yields a typed :class:`TaskResult`. The first failure stops the rest of the plan and says why.
Before anything moves, every task is checked against the competency library and the robot layer's
safety limits; one refusal refuses the whole plan (no robot moves).

``stop()``, ``hold()`` and ``land()`` pre-empt a running plan at once, from any thread, and never
go through the language model; :meth:`Dispatcher.override` recognises them in operator text.
Events (operator messages as in the paper's Table 1, progress, the UGV's path, found landmarks)
go to ``on_event``.
"""

from __future__ import annotations

import re
import threading
from collections.abc import Callable
from typing import Any

from multibot.core.competency import CompetencyLibrary
from multibot.core.errors import RefusalError, SafetyError
from multibot.core.landmarks import LandmarkLibrary
from multibot.core.tasks import Plan, Task
from multibot.robots.interface import RobotTeam
from multibot.robots.layer import Detector, Event, LayerConfig, Preempted, RobotLayer
from multibot.robots.missions.base import (
    TaskFailed,
    TaskHandler,
    TaskResult,
    TaskStatus,
    handler_for,
)
from multibot.robots.site import Site

__all__ = ["Dispatcher", "Event", "TaskResult", "TaskStatus"]

OVERRIDES = {"stop": "stop", "halt": "stop", "abort": "stop", "cancel": "stop",
             "emergency stop": "stop", "hold": "hold", "wait": "hold", "pause": "hold",
             "land": "land", "land now": "land"}
_OVERRIDE_RE = re.compile(r"^\s*(?:please\s+)?(?:all\s+|robots?\s+)?([a-z ]+?)[\s.!]*$")


class Dispatcher:
    """Runs plans on a :class:`RobotTeam`; thread-safe pre-emption."""

    def __init__(self, team: RobotTeam, library: CompetencyLibrary, landmarks: LandmarkLibrary,
                 *, on_event: Callable[[Event], None] | None = None,
                 detector: Detector | None = None, config: LayerConfig | None = None,
                 pixel_to_floor: Callable[..., tuple[float, float]] | None = None,
                 site: Site | None = None) -> None:
        self.library = library
        self.landmarks = landmarks
        self._on_event = on_event
        self.layer = RobotLayer(team, library, landmarks, detector=detector, config=config,
                                emit=self._emit, pixel_to_floor=pixel_to_floor, site=site)
        self._run_lock = threading.Lock()
        self.running: Task | None = None
        self.events: list[Event] = []

    def _emit(self, event: Event) -> None:
        self.events.append(event)
        if self._on_event is not None:
            self._on_event(event)

    # ------------------------------------------------------------------ checks
    def handlers(self, plan: Plan) -> list[TaskHandler]:
        """One handler per task; raises :class:`SafetyError` if any task is refused."""
        out = []
        for i, code in enumerate(plan.tasks, 1):
            cls = handler_for(code.robot, code.task)
            if cls is None:
                raise SafetyError(f"task {i} ({code.robot}.{code.task}): no such robot task")
            handler = cls(self.layer, code)
            try:
                handler.check()
            except RefusalError as exc:
                raise SafetyError(f"task {i} ({code}): {exc.reason}") from None
            out.append(handler)
        return out

    def check(self, plan: Plan) -> None:
        """Refuse (``SafetyError``) a plan the robot layer must not start."""
        if plan.error is not None:
            raise SafetyError(plan.error)
        self.handlers(plan)

    # ------------------------------------------------------------------ execution
    def execute(self, plan: Plan) -> list[TaskResult]:
        """Run ``plan`` in order; the results of the tasks run (the last one the failure, if any).
        A refused plan returns one failed result for the refused task and moves nothing."""
        with self._run_lock:
            self.layer.clear_preempt()
            if plan.error is not None or not plan.tasks:
                reason = plan.error or "the plan has no tasks"
                self._emit(Event("done", f"Refused: {reason}", data={"success": False}))
                return []
            try:
                handlers = self.handlers(plan)
            except SafetyError as exc:
                bad = _refused_index(exc.reason, len(plan.tasks))
                t = self.layer.now()
                self._emit(Event("done", f"Refused: {exc.reason}", data={"success": False}))
                return [TaskResult(plan.tasks[bad], TaskStatus.FAILED, f"refused: {exc.reason}",
                                   started=t, finished=t)]
            self._emit(Event("plan", "Obtained the task, executing.",
                             data={"tasks": [t.to_dict() for t in plan.tasks]}))
            results = []
            for handler in handlers:
                result = self._run_one(handler)
                results.append(result)
                if not result.success:
                    break
            ok = len(results) == len(plan.tasks) and all(r.success for r in results)
            last = results[-1]
            msg = "All tasks completed." if ok else f"Stopped at {last.task}: {last.reason}"
            self._emit(Event("done", msg, data={"success": ok}))
            return results

    def _run_one(self, handler: TaskHandler) -> TaskResult:
        code, layer = handler.code, self.layer
        self.running = code
        start = layer.now()
        self._emit(Event("task", f"Executing {code}.", code.robot, code.task,
                         {"params": dict(code.params)}))
        status, reason, data = TaskStatus.SUCCEEDED, "", {}
        try:
            data = handler.run()
        except Preempted as exc:
            status, reason = TaskStatus.PREEMPTED, exc.reason
        except TaskFailed as exc:
            status, reason = TaskStatus.FAILED, exc.reason
            layer.halt()
        except RefusalError as exc:
            status, reason = TaskStatus.FAILED, f"refused: {exc.reason}"
            layer.halt()
        except Exception as exc:  # noqa: BLE001 - a fault in a handler stops the robots too
            status, reason = TaskStatus.FAILED, f"internal error: {type(exc).__name__}: {exc}"
            layer.halt()
        finally:
            self.running = None
        result = TaskResult(code, status, reason, data, start, layer.now())
        text = "done" if result.success else f"{status.value}: {reason}"
        self._emit(Event("result", f"{code}: {text}", code.robot, code.task, result.to_dict()))
        return result

    # ------------------------------------------------------------------ pre-emption
    def stop(self) -> None:
        """Stop now: the UGV halts, the UAV holds; a running plan ends as pre-empted."""
        self._preempt("stopped by the operator", "stop")

    def hold(self) -> None:
        """Hold position now (as ``stop``; the UAV keeps hovering)."""
        self._preempt("held by the operator", "hold")

    def land(self) -> None:
        """The UAV lands now, the UGV halts; a running plan ends as pre-empted."""
        self._preempt("landing ordered by the operator", "land")

    def _preempt(self, reason: str, action: str) -> None:
        self.layer.preempt(reason, action)
        self._emit(Event("stop", reason.capitalize() + ".", data={"action": action}))

    def override(self, text: str) -> bool:
        """If ``text`` is an operator override (stop/hold/land), act on it at once and return
        True; the language model never sees it."""
        m = _OVERRIDE_RE.match(text.lower())
        action = OVERRIDES.get(m.group(1).strip()) if m else None
        if action is None:
            return False
        {"stop": self.stop, "hold": self.hold, "land": self.land}[action]()
        return True

    # ------------------------------------------------------------------ views for UIs
    def occupancy(self) -> tuple[Any, tuple[float, float], float]:
        """The UGV's map: probability grid (numpy, ``[row=y, col=x]``), origin [m], resolution
        [m]. Safe from any thread (a copy)."""
        with self.layer.lock:
            grid, origin, res = self.layer.ugv.occupancy()
            return grid.copy(), origin, res

    def status(self) -> dict[str, Any]:
        """What the robot layer believes now (its estimates, not ground truth), JSON-able."""
        with self.layer.lock:
            nav = self.layer.ugv
            p = nav.pose
            return {"running": None if self.running is None else self.running.to_dict(),
                    "preempted": self.layer.preempted,
                    "ugv_estimate": {"x": p.x, "y": p.y, "yaw": p.yaw},
                    "ugv_path": [list(q) for q in nav.path] if nav.path else None,
                    "ugv_goal": list(nav.goal) if nav.goal else None,
                    "landmarks": self.landmarks.to_dict()}

    def close(self) -> None:
        self.layer.close()

    def __enter__(self) -> Dispatcher:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def _refused_index(reason: str, n: int) -> int:
    m = re.match(r"task (\d+) ", reason)
    return min(int(m.group(1)) - 1, n - 1) if m else 0
