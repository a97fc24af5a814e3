"""Dispatch: the Clue Core's half that drives the robots (paper §2.2.1, Figure 5).

A plan's tasks run in order; each waits for its completion flag (the handler returning) and
yields a typed :class:`TaskResult`. The first failure stops the rest of the plan and says why.

A plan whose tasks say which tasks they wait for (``after``, shared/CONTRACT.md) runs as a
graph: every task whose dependencies succeeded starts at once, in a thread of its own (one task
per robot at a time, in plan order), so branches run in parallel on the robots' one clock; a
failed task stops only the tasks that depend on it (``skipped``), and every task still gets its
typed result. UAVs looking for the same digit at the same time split the area between them.

In a fleet, a task for a robot type (``uav``) goes to the robot that can finish it soonest, and
a chain of such tasks one after the other ("a car ..., then the car ...") to one robot
(``multibot.core.allocate``); the plan keeps the choice (``Plan.assigned``).
Before anything moves, every task is checked against the competency library and the robot layer's
safety limits; one refusal refuses the whole plan (no robot moves).

``stop()``, ``hold()`` and ``land()`` pre-empt a running plan at once, from any thread, and never
go through the language model; :meth:`Dispatcher.override` recognises them in operator text.
``stop("uav2")`` stops one robot: the tasks it drives end as pre-empted, the others go on.
Events (operator messages as in the paper's Table 1, progress, the UGV's path, found landmarks)
go to ``on_event``.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from multibot.core.allocate import allocate
from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import RefusalError, SafetyError
from multibot.domain.fleet import robot_type
from multibot.domain.landmarks import LandmarkLibrary
from multibot.domain.overrides import override_action
from multibot.domain.site import Site
from multibot.domain.tasks import Plan, Task, TaskResult, TaskStatus
from multibot.robots.events import (
    MissionEvent,
    Note,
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
        self.running: Task | None = None  # the task started last, while one runs
        self.active: dict[str, Task] = {}  # the task each robot is carrying out now
        self.events: list[MissionEvent] = []

    def _emit(self, event: MissionEvent) -> None:
        self.events.append(event)
        if self._on_event is not None:
            self._on_event(event)

    # ------------------------------------------------------------------ checks
    def handlers(self, plan: Plan) -> list[TaskHandler]:
        """One handler per task; raises :class:`SafetyError` if any task is refused."""
        out = []
        robots = self.layer.team.robots
        for i, code in enumerate(plan.tasks, 1):
            if code.robot not in robots:
                raise SafetyError(f"task {i} ({code.robot}.{code.task}): no robot "
                                  f"{code.robot!r} here; the robots are {', '.join(robots)}")
            for j in plan.waits_for(i - 1):
                if not (isinstance(j, int) and 0 <= j < i - 1):
                    raise SafetyError(f"task {i} ({code}): it can only wait for a task before "
                                      f"it, not {j!r}")
            cls = handler_for(robot_type(code.robot), code.task)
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
        plan = self.allocate(plan)
        try:
            self.handlers(plan)
        except SafetyError as exc:
            return Plan(plan.tasks, error=exc.reason, assigned=plan.assigned)
        return plan

    def allocate(self, plan: Plan) -> Plan:
        """``plan`` with each task for a robot type given to one robot of that type: the one
        that can finish it soonest, from the robot layer's pose estimates and landmarks."""
        names = list(self.layer.team.robots)
        if all(t.robot in names for t in plan.tasks):
            return plan
        poses = self.poses()

        def pose(name: str) -> tuple[float, float] | None:
            p = poses.get(name)
            return None if p is None else (p.x, p.y)

        def landmark(number: int) -> tuple[float, float] | None:
            mark = self.landmarks.get(number)
            return None if mark is None else (mark.x, mark.y)

        with self.layer.lock:
            busy = frozenset(self.layer.busy)
        return allocate(plan, self.library, names, pose, landmark, busy)

    # ------------------------------------------------------------------ execution
    def execute(self, plan: Plan) -> list[TaskResult]:
        """Run ``plan``; the results of the tasks run (in order: the last one the failure, if
        any). A plan with ``after`` runs as a graph and has a result for every task (those not
        run ``skipped``). A refused plan (see :meth:`vet`) returns no results, moves nothing."""
        with self._run_lock:
            self.layer.clear_preempt()
            plan = self.vet(plan)
            if plan.error is not None or not plan.tasks:
                reason = plan.error or "the plan has no tasks"
                self._emit(PlanDone(message=f"Refused: {reason}", success=False))
                return []
            handlers = self.handlers(plan)
            self._emit(PlanStarted(message="Obtained the task, executing.", tasks=plan.tasks))
            for line in plan.assigned:
                self._emit(Note(message=f"Assigned {line}."))
            with self.layer.lock:
                self.layer.found.clear()
            if plan.sequential:
                results = []
                for handler in handlers:
                    result = self._run_one(handler)
                    results.append(result)
                    if not result.success:
                        break
            else:
                results = self._run_graph(plan, handlers)
            ok = len(results) == len(plan.tasks) and all(r.success for r in results)
            last = next((r for r in results if not r.success and
                         r.status is not TaskStatus.SKIPPED), results[-1])
            msg = "All tasks completed." if ok else f"Stopped at {last.task}: {last.reason}"
            self._emit(PlanDone(message=msg, success=ok))
            return results

    def _run_graph(self, plan: Plan, handlers: list[TaskHandler]) -> list[TaskResult]:
        """Every task whose dependencies succeeded, at once, one thread each (a robot does one
        task at a time, in plan order); a task whose dependency failed is skipped."""
        n = len(handlers)
        waits = [plan.waits_for(i) for i in range(n)]
        _split_searches(plan, handlers, waits, self.poses())
        results: list[TaskResult | None] = [None] * n
        started: set[int] = set()
        finished: list[tuple[int, TaskResult, threading.Event]] = []
        cond = threading.Condition()
        clock, layer = self.layer.clock, self.layer

        def worker(i: int, release: threading.Event) -> None:
            clock.wait_turn()  # branches take turns from their first step on
            try:
                result = self._run_one(handlers[i])
            except BaseException as exc:  # noqa: BLE001 - never lose a branch's result
                result = TaskResult(handlers[i].code, TaskStatus.FAILED,
                                    f"internal error: {exc}")
            with cond:
                finished.append((i, result, release))
                cond.notify_all()
            release.wait()  # the scheduler has started what depended on it: now let time run
            clock.leave_branch()

        with cond:
            while True:
                for i, result, _ in finished:
                    results[i] = result
                    with layer.lock:
                        layer.busy.difference_update(handlers[i].robots)
                done_now = [release for _, _, release in finished]
                finished.clear()
                self._skip_blocked(plan, handlers, waits, results, started)
                claimed: set[str] = set()
                starting: list[threading.Thread] = []
                for i in range(n):
                    if i in started:
                        continue
                    robots = set(handlers[i].robots)
                    ready = all(results[j] is not None and results[j].success  # type: ignore[union-attr]
                                for j in waits[i])
                    with layer.lock:
                        free = not (robots & (layer.busy | claimed))
                        if ready and free and layer.preempted is None:
                            layer.busy.update(robots)
                            started.add(i)
                            clock.enter_branch()  # every new branch counted before any runs
                            starting.append(threading.Thread(
                                target=worker, args=(i, threading.Event()), daemon=True,
                                name=f"multibot-task-{i:03d}"))
                    claimed |= robots
                for thread in starting:
                    thread.start()
                starting.clear()
                for release in done_now:
                    release.set()
                if all(r is not None for r in results):
                    break
                if len(started) == sum(r is not None for r in results) and not finished:
                    # nothing runs and nothing can start (pre-empted): the rest is skipped
                    for i in range(n):
                        if results[i] is None:
                            results[i] = _skipped(handlers[i].code, layer.preempted or
                                                  "not run: the plan was stopped")
                            started.add(i)
                    break
                cond.wait(0.2)
        return [r for r in results if r is not None]

    def _skip_blocked(self, plan: Plan, handlers: list[TaskHandler],
                      waits: list[tuple[int, ...]], results: list[TaskResult | None],
                      started: set[int]) -> None:
        """Mark skipped every task not started that waits (directly or not) for a task that
        did not succeed."""
        changed = True
        while changed:
            changed = False
            for i, result in enumerate(results):
                if result is not None or i in started:
                    continue
                bad = next((j for j in waits[i] if results[j] is not None and
                            not results[j].success), None)  # type: ignore[union-attr]
                if bad is not None:
                    code = handlers[bad].code
                    skipped = _skipped(handlers[i].code, f"not run: task {bad + 1} "
                                       f"({code.robot}.{code.task}) did not succeed")
                    results[i] = skipped
                    started.add(i)
                    self._emit(TaskFinished(message=f"{handlers[i].code}: skipped",
                                            robot=handlers[i].code.robot,
                                            task=handlers[i].code.task, result=skipped))
                    changed = True

    def _run_one(self, handler: TaskHandler) -> TaskResult:
        code, layer = handler.code, self.layer
        self.running = code
        self.active[code.robot] = code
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
            self._halt(handler)
        except RefusalError as exc:
            status, reason = TaskStatus.FAILED, f"refused: {exc.reason}"
            self._halt(handler)
        except Exception as exc:  # noqa: BLE001 - a fault in a handler stops the robots too
            status, reason = TaskStatus.FAILED, f"internal error: {type(exc).__name__}: {exc}"
            self._halt(handler)
        finally:
            self.active.pop(code.robot, None)
            self.running = next(iter(self.active.values()), None)
        result = TaskResult(code, status, reason, data, start, layer.now())
        text = "done" if result.success else f"{status.value}: {reason}"
        self._emit(TaskFinished(message=f"{code}: {text}", robot=code.robot, task=code.task,
                                result=result))
        return result

    def _halt(self, handler: TaskHandler) -> None:
        """After a failure: the robots of that task stop (all of them in a plain plan)."""
        if len(self.layer.team.robots) <= 2:
            self.layer.halt()
        else:
            for name in handler.robots:
                self.layer.halt(robot=name)

    # ------------------------------------------------------------------ pre-emption
    def stop(self, robot: str | None = None, action: str = "stop") -> None:
        """Stop now: UGVs halt, UAVs hold; a running plan ends as pre-empted. ``robot``: only
        that one (and the tasks it drives) with ``action`` (stop, hold, land); the rest go on."""
        if robot is not None:
            if robot not in self.layer.team.robots:
                raise LookupError(f"no robot {robot!r}; the robots are "
                                  f"{', '.join(self.layer.team.robots)}")
            what = {"land": "landing ordered", "hold": "held"}.get(action, "stopped")
            self.layer.preempt(f"{robot} {what} by the operator", action, robot)
            self._emit(Stopped(message=f"{robot} {what} by the operator.", action=action,
                               robot=robot))
            return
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
    def occupancy(self, robot: str | None = None) -> tuple[Any, tuple[float, float], float]:
        """A UGV's map (``robot``, default the first UGV): probability grid (numpy,
        ``[row=y, col=x]``), origin [m], resolution [m]. Safe from any thread (a copy)."""
        with self.layer.lock:
            navs = self.layer.navigators
            nav = navs[robot] if robot is not None else next(iter(navs.values()))
            grid, origin, res = nav.occupancy()
            return grid.copy(), origin, res

    def poses(self) -> dict[str, Pose]:
        """Each robot's pose as the robot layer estimates it (the UAVs' state estimates, the
        UGVs' SLAM poses), by robot name. Never ground truth."""
        layer = self.layer
        with layer.lock:
            out = {n: p.odometry().pose for n, p in layer.pilots.items()}
            out.update({n: nav.pose for n, nav in layer.navigators.items()})
            return {n: out[n] for n in layer.team.robots}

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
                for nav in layer.navigators.values():
                    nav.update()
            finally:
                layer.lock.release()

    def status(self) -> dict[str, Any]:
        """What the robot layer believes now (its estimates, not ground truth), JSON-able."""
        with self.layer.lock:
            nav = next(iter(self.layer.navigators.values()))
            p = nav.pose
            return {"running": None if self.running is None else self.running.to_dict(),
                    "tasks": {name: code.to_dict() for name, code in self.active.items()},
                    "robots": {name: view.to_dict() for name, view in self.robots().items()},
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



def _skipped(code: Task, reason: str) -> TaskResult:
    return TaskResult(code, TaskStatus.SKIPPED, reason)


def _ancestors(waits: list[tuple[int, ...]]) -> list[set[int]]:
    """For each task, every task it waits for, directly or not (``after`` points backwards)."""
    out: list[set[int]] = []
    for deps in waits:
        seen: set[int] = set()
        for j in deps:
            seen |= {j} | out[j]
        out.append(seen)
    return out


def _split_searches(plan: Plan, handlers: list[TaskHandler], waits: list[tuple[int, ...]],
                    poses: dict[str, Pose]) -> None:
    """UAVs told to search at the same time (neither task waits for the other) split the area:
    strips side by side along x, the westmost UAV the westmost strip. Those looking for the
    same digit are partners (the first to confirm it ends the others' search); one looking for
    another digit flies its strip first, then the rest, with the others' sightings as tips."""
    anc = _ancestors(waits)
    searches = [i for i, code in enumerate(plan.tasks)
                if code.task == "searchNum" and robot_type(code.robot) == "uav"]
    for i in searches:
        together = [j for j in searches if j == i or (j not in anc[i] and i not in anc[j])]
        robots = sorted({plan.tasks[j].robot for j in together},
                        key=lambda r: (poses[r].x, r) if r in poses else (0.0, r))
        if len(robots) < 2:
            continue
        me, number = plan.tasks[i].robot, plan.tasks[i].params["number"]
        handlers[i].part = (robots.index(me), len(robots))
        handlers[i].partners = tuple(sorted(
            {plan.tasks[j].robot for j in together if plan.tasks[j].params["number"] == number}
            - {me}))
