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

import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import RefusalError, SafetyError
from multibot.domain.landmarks import LandmarkLibrary
from multibot.domain.overrides import override_action
from multibot.domain.site import Site
from multibot.domain.tasks import Plan, Task, TaskResult, TaskStatus
from multibot.robots.events import (
    MissionEvent,
    PlanDone,
    PlanStarted,
    Stopped,
    TaskFinished,
    TaskStarted,
)
from multibot.robots.interface import Pose, RobotTeam
from multibot.robots.layer import Detector, LayerConfig, Preempted, RobotLayer
from multibot.robots.missions import handler_for
from multibot.robots.missions.base import TaskFailed, TaskHandler

__all__ = ["Dispatcher", "MissionEvent", "RobotView", "TaskResult", "TaskStatus"]

MOVING = 0.02  # [m/s], [rad/s] a UGV slower than this (both) shows as idle


@dataclass(frozen=True)
class RobotView:
    """One robot as the robot layer sees it: its estimated pose, its state, its battery."""

    name: str
    kind: str  # "uav" or "ugv"
    pose: Pose  # the robot layer's estimate, never ground truth
    state: str  # UAV: its flight mode; UGV: "driving" or "idle"
    battery: float  # fraction of full
    collisions: int | None = None  # UGV: collision events so far

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"x": self.pose.x, "y": self.pose.y, "z": self.pose.z,
                               "yaw": self.pose.yaw, "state": self.state,
                               "battery": self.battery}
        if self.collisions is not None:
            out["collisions"] = self.collisions
        return out



class Dispatcher:
    """Runs plans on a :class:`RobotTeam`; thread-safe pre-emption."""

    def __init__(self, team: RobotTeam, library: CompetencyLibrary, landmarks: LandmarkLibrary,
                 *, on_event: Callable[[MissionEvent], None] | None = None,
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
        self.events: list[MissionEvent] = []

    def _emit(self, event: MissionEvent) -> None:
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

    def vet(self, plan: Plan) -> Plan:
        """The plan as the robot layer takes it: ``plan`` itself, or, refused by a safety
        limit, the same tasks with ``error`` saying which task and why. A refusal, whether the
        planner's or the robot layer's, always has this one shape: a plan with ``error``."""
        if plan.error is not None:
            return plan
        try:
            self.handlers(plan)
        except SafetyError as exc:
            return Plan(plan.tasks, error=exc.reason)
        return plan

    # ------------------------------------------------------------------ execution
    def execute(self, plan: Plan) -> list[TaskResult]:
        """Run ``plan`` in order; the results of the tasks run (the last one the failure, if any).
        A refused plan (see :meth:`vet`) returns no results and moves nothing."""
        with self._run_lock:
            self.layer.clear_preempt()
            plan = self.vet(plan)
            if plan.error is not None or not plan.tasks:
                reason = plan.error or "the plan has no tasks"
                self._emit(PlanDone(message=f"Refused: {reason}", success=False))
                return []
            handlers = self.handlers(plan)
            self._emit(PlanStarted(message="Obtained the task, executing.", tasks=plan.tasks))
            results = []
            for handler in handlers:
                result = self._run_one(handler)
                results.append(result)
                if not result.success:
                    break
            ok = len(results) == len(plan.tasks) and all(r.success for r in results)
            last = results[-1]
            msg = "All tasks completed." if ok else f"Stopped at {last.task}: {last.reason}"
            self._emit(PlanDone(message=msg, success=ok))
            return results

    def _run_one(self, handler: TaskHandler) -> TaskResult:
        code, layer = handler.code, self.layer
        self.running = code
        start = layer.now()
        self._emit(TaskStarted(message=f"Executing {code}.", robot=code.robot, task=code.task,
                               code=code))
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
        self._emit(TaskFinished(message=f"{code}: {text}", robot=code.robot, task=code.task,
                                result=result))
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
        self._emit(Stopped(message=reason.capitalize() + ".", action=action))

    def override(self, text: str) -> bool:
        """If ``text`` is an operator override (stop/hold/land), act on it at once and return
        True; the language model never sees it."""
        action = override_action(text)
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

    def poses(self) -> dict[str, Pose]:
        """Each robot's pose as the robot layer estimates it (the UAV's state estimate, the
        UGV's SLAM pose), by robot name. Never ground truth."""
        layer = self.layer
        with layer.lock:
            return {layer.uav.driver.name: layer.uav.odometry().pose,
                    layer.ugv.driver.name: layer.ugv.pose}

    def robots(self) -> dict[str, RobotView]:
        """Every robot as the robot layer sees it (estimates and driver status), by name."""
        poses = self.poses()
        team = self.layer.team
        out: dict[str, RobotView] = {}
        for name, uav in team.uavs().items():
            st = uav.status()
            mode = st.mode.value if st.mode is not None else "unknown"
            out[name] = RobotView(name, "uav", poses[name], mode, st.battery)
        for name, ugv in team.ugvs().items():
            st, twist = ugv.status(), ugv.odometry().twist
            moving = abs(twist.vx) > MOVING or abs(twist.wz) > MOVING
            out[name] = RobotView(name, "ugv", poses[name], "driving" if moving else "idle",
                                  st.battery, st.collisions)
        return out

    def refresh(self) -> None:
        """Between plans, keep the UGV's map and pose estimate current (manual driving);
        does nothing while a plan runs or another thread holds the robot layer."""
        layer = self.layer
        if self.running is None and layer.lock.acquire(blocking=False):
            try:
                layer.ugv.update()
            finally:
                layer.lock.release()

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

