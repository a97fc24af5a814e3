"""One operator session: the composition that the console and the dashboard both run.

World + simulator in real time (or x N) in a background thread, the language planner
(multibot/core/planner.py), the dispatcher (multibot/core/dispatch.py) over the shared landmark
library, the mission log, manual control and the trial timer. Typed commands go through a small
queue: one plan runs at a time, the next few wait their turn, more are refused, and the operator
is told which. ``stop()`` halts the robots at once from any thread, through the dispatcher and
the drivers, never through the language model; a plan still being worked out is dropped.

Every log event, every raw reply of the language backend and every manual command also goes to
the session's audit log (multibot/audit.py), so an operator can answer "why did the drone move?".

Control modes are the paper's three conditions (§3.2): ``multibotgpt`` (typed commands only),
``mix`` (typed commands for the UAV, the operator drives the UGV by hand) and ``participant``
(both robots by hand, typed commands refused).
"""

from __future__ import annotations

import os
import threading
import time
from collections import deque
from pathlib import Path
from typing import Any

import numpy as np

from multibot.app.robots import DEFAULT_ROBOTS
from multibot.audit import AuditLog
from multibot.domain.competency import CompetencyLibrary, default_library
from multibot.domain.errors import MultibotError, RefusalError
from multibot.domain.fleet import robot_type
from multibot.domain.overrides import override_action, robot_override
from multibot.robots.events import (
    LandmarkFound,
    MissionEvent,
    PlanDone,
    PlanStarted,
    Stopped,
    TaskFinished,
)
from multibot.sim.world import WorldSpec
from multibot.ui.events import EventLog, Level
from multibot.ui.manual import ManualControl
from multibot.ui.mission import STOP_TEXT, Job, Submission, summary
from multibot.ui.runtime import Runtime
from multibot.ui.trials import CONDITION_NAMES, CONDITIONS, TrialRecorder

QUEUE_LIMIT = 3  # typed commands that may wait behind the running one
DEFAULT_RESULTS = Path("results") / "trials.jsonl"
TICK = 0.1  # [s] dead-man and trial checks
SLOW_PLANNING = 3.0  # [s] of planning before the log says the model is still working
TRIAL_REACH_RADIUS = 1.0  # [m] the UGV this close to the trial's sticker completes it
MANUAL_ROBOTS = {"multibotgpt": frozenset(), "mix": frozenset({"ugv"}),
                 "participant": frozenset({"uav", "ugv"})}
MANUAL_REASON = {
    "multibotgpt": "MultiBotGPT Control: choose Mix or Participant Control to drive by hand",
    "mix": "in Mix Control MultiBotGPT flies the UAV; you drive the UGV",
    "participant": "",
}


class Session:
    """Everything an operator interface drives; thread-safe, one per process."""

    def __init__(self, *, seed: int = 0, realtime_factor: float = 1.0,
                 backend: str | None = None, library: CompetencyLibrary | None = None,
                 results_path: str | Path = DEFAULT_RESULTS, queue_limit: int = QUEUE_LIMIT,
                 planner: Any = None, runtime: Runtime | None = None,
                 world: WorldSpec | None = None, world_label: str | None = None,
                 robots: str = DEFAULT_ROBOTS, audit: AuditLog | None = None) -> None:
        self.seed = seed
        self.world_label = world_label or f"seed {seed}"
        self.realtime_factor = realtime_factor
        self.library = library or default_library()
        self.audit = audit or AuditLog()
        self.audit.record("session", seed=seed, world=self.world_label,
                          realtime_factor=realtime_factor, backend=backend, pid=os.getpid())
        self.events = EventLog(sink=self._audit_event)
        self.runtime = runtime or Runtime(seed=seed, realtime_factor=realtime_factor,
                                          library=self.library, on_event=self._on_robot_event,
                                          world=world, robots=robots)
        self._current: Job | None = None
        self.world = self.runtime.world
        # the world decides the arena and names the robots
        self.library = self.library.for_site(self.world.site).for_fleet(
            r.name for r in self.world.robots)
        self.manual = ManualControl(self.runtime.dispatcher.layer,
                                    audit=lambda **f: self.audit.record("manual", **f))
        self.trials = TrialRecorder(results_path, seed=seed)
        self.queue_limit = queue_limit
        self.mode = "multibotgpt"
        self._backend = backend
        self._planner = planner
        self._planner_error: str | None = None
        self._planner_ready = threading.Event()
        if planner is not None:
            self._planner_ready.set()
        self._cond = threading.Condition()
        self._queue: deque[Job] = deque()
        self._closed = threading.Event()
        self._threads: list[threading.Thread] = []

    @property
    def backend_name(self) -> str:
        """The language backend's name (the configured one while it is still loading)."""
        name = getattr(getattr(self._planner, "backend", None), "name", None) or self._backend
        if name is None:
            try:
                from multibot.core.config import load_config

                name = load_config().backend
            except MultibotError:
                name = "embedded default"
        return str(name)

    # ------------------------------------------------------------------ life cycle
    def start(self) -> Session:
        self.runtime.start()
        for target, name in ((self._load_planner, "planner-load"), (self._work, "mission"),
                             (self._ticker, "ticker")):
            thread = threading.Thread(target=target, name=f"multibot-{name}", daemon=True)
            thread.start()
            self._threads.append(thread)
        return self

    def close(self) -> None:
        if self._closed.is_set():
            return
        self.stop(source="shutdown", quiet=True)
        self._closed.set()
        with self._cond:
            self._cond.notify_all()
        for thread in self._threads:
            thread.join(timeout=5)
        self.runtime.close()
        self.trials.close()
        self.audit.record("closed")
        self.audit.close()
        if self._planner is not None and hasattr(self._planner, "close"):
            self._planner.close()

    def __enter__(self) -> Session:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _load_planner(self) -> None:
        if self._planner is not None:
            return
        try:
            from multibot.core.planner import make_planner

            self._planner = make_planner(self._backend, self.library)
        except (MultibotError, ImportError, OSError) as exc:
            self._planner_error = f"the language backend could not start: {exc}"
            self.events.append("error", self._planner_error, level="error")
        finally:
            self._planner_ready.set()

    # ------------------------------------------------------------------ commands
    def submit(self, command: str, *, source: str = "operator") -> Submission:
        """Queue a typed command; returns at once whether it runs, waits, or is refused."""
        text = " ".join(command.split())
        action = override_action(text)
        if action is not None:  # stop / hold / land: at once, the model never sees it
            self.stop(source=source, action=action)
            return Submission("stopped", text)
        one = robot_override(text)
        if one is not None:  # "stop uav2": that robot only, at once
            if one[1] not in self.runtime.team.robots:
                why = (f"no robot {one[1]!r}; the robots are "
                       f"{', '.join(self.runtime.team.robots)}")
                self.events.append("refused", f"Refused: {why}.", level="warning", command=text)
                return Submission("refused", text, why)
            self.runtime.stop(one[0], robot=one[1])
            self.events.append("stop", f"{one[0].upper()} {one[1]} ({source}): the other "
                               "robots carry on.", level="warning", sim_time=self.runtime.now(),
                               action=one[0], robot=one[1])
            return Submission("stopped", text)
        if text:  # logged first, so that it comes before anything the plan says
            self.events.append("command", text, source=source)
        refusal = self._refusal(text)
        position = 0
        if refusal is None:
            with self._cond:
                # the head of the queue is as good as running when the worker has not taken it
                waiting = len(self._queue) - (self._current is None and bool(self._queue))
                if waiting >= self.queue_limit:
                    refusal = (f"{waiting} commands are already waiting: STOP, or wait "
                               "for the running plan to finish")
                else:
                    busy = self._current is not None or bool(self._queue)
                    self._queue.append(Job(text, source))
                    position = waiting + 1 if busy else 0
                    self._cond.notify_all()
        if refusal is not None:
            self.events.append("refused", f"Refused: {refusal}.", level="warning", command=text)
            return Submission("refused", text, refusal)
        if position:
            self.events.append("queued", f"Queued (position {position}): a plan is running; "
                               "this one runs after it. Type stop to cancel all.", command=text,
                               position=position)
            return Submission("queued", text, position=position)
        return Submission("accepted", text)

    def _refusal(self, text: str) -> str | None:
        if not text:
            return "the command is empty"
        if self._closed.is_set():
            return "the session is closing"
        if self.mode == "participant":
            return ("Participant Control: you drive both robots by hand; choose MultiBotGPT or "
                    "Mix Control to give typed commands")
        if self._planner_error is not None:
            return self._planner_error
        return None

    def stop(self, *, source: str = "operator", action: str = "stop",
             quiet: bool = False) -> None:
        """Halt every robot now and drop what is queued; never waits for the language model.
        ``action``: ``stop`` or ``hold`` (UGV stops, UAV hovers) or ``land`` (UAV lands)."""
        self.runtime.stop(action)
        self.manual.release_all()
        with self._cond:
            dropped = len(self._queue)
            for job in self._queue:
                job.cancelled = True
            self._queue.clear()
            if self._current is not None:
                self._current.cancelled = True
            self._cond.notify_all()
        if not quiet:
            extra = f"; {dropped} queued command(s) dropped" if dropped else ""
            what = STOP_TEXT.get(action, STOP_TEXT["stop"])
            self.events.append("stop", f"{action.upper()} ({source}): {what}{extra}.",
                               level="warning", sim_time=self.runtime.now(), action=action)

    @property
    def busy(self) -> bool:
        with self._cond:
            return self._current is not None or bool(self._queue)

    def wait_idle(self, timeout: float | None = None) -> bool:
        """Block until no plan runs or waits; False if ``timeout`` [s] passed first."""
        deadline = None if timeout is None else time.monotonic() + timeout
        with self._cond:
            while self._current is not None or self._queue:
                left = None if deadline is None else deadline - time.monotonic()
                if left is not None and left <= 0:
                    return False
                self._cond.wait(0.2 if left is None else min(0.2, left))
        return True

    def _work(self) -> None:
        while not self._closed.is_set():
            with self._cond:
                while not self._queue and not self._closed.is_set():
                    self._cond.wait(0.5)
                if self._closed.is_set():
                    return
                job = self._current = self._queue.popleft()
                job.started = time.monotonic()
            try:
                self._run(job)
            except Exception as exc:  # a bug must not kill the console: say it, carry on
                self.events.append("error", f"internal error running \"{job.command}\": {exc!r}",
                                   level="error")
                self.runtime.stop()
            finally:
                with self._cond:
                    self._current = None
                    self._cond.notify_all()

    def _run(self, job: Job) -> None:
        self._planner_ready.wait()
        if self._planner is None:
            self.events.append("refused", f"Refused: {self._planner_error}", level="warning")
            return
        plan = self._planner.plan(job.command)
        for raw in getattr(self._planner, "last_replies", None) or []:
            self.audit.record("reply", backend=self.backend_name, command=job.command,
                              reply=raw)
        if job.cancelled:
            self.events.append("stop", f"Dropped \"{job.command}\": stopped while planning.",
                               level="warning")
            return
        plan = self.runtime.vet(plan)  # the planner's and the robot layer's refusals alike
        if not plan.ok or not plan.tasks:
            self.events.append("refused", f"Cannot do that: {plan.error or 'no tasks'}",
                               level="warning", command=job.command)
            return
        if self.mode == "mix" and any(robot_type(t.robot) != "uav" for t in plan.tasks):
            self.events.append("refused", "Refused in Mix Control: you drive the UGV yourself; "
                               "ask only for the UAV.", level="warning", plan=plan.to_dict())
            return
        job.plan = plan
        lines = "; ".join(f"{i}. {t}" for i, t in enumerate(plan.tasks, 1))
        self.events.append("plan", f"Plan: {lines}", plan=plan.to_dict())
        t0 = self.runtime.now()
        results = self.runtime.execute(plan)
        ok, text = summary(plan, results, self.runtime.now() - t0)
        self.events.append("done", text, level="success" if ok else "error",
                           sim_time=self.runtime.now(), success=ok, results=results)

    def _audit_event(self, event: Any) -> None:
        """Every log event into the audit log, with its data (plans, results, positions)."""
        reserved = ("t", "session", "seq", "kind", "level", "text", "sim_time", "data")
        fields = {k: v for k, v in event.data.items() if k not in reserved}
        clashing = {k: v for k, v in event.data.items() if k in reserved}
        self.audit.record(event.kind, level=event.level, text=event.text,
                          sim_time=event.sim_time, **fields,
                          **({"data": clashing} if clashing else {}))

    def _on_robot_event(self, event: MissionEvent) -> None:
        """A dispatcher event: keep the running job's progress, log the operator lines."""
        job = self._current
        if isinstance(event, PlanDone | Stopped):  # the session says these itself, with context
            return
        if job is not None:
            robots = self.runtime.robots()
            name = event.robot if event.robot in robots and robot_type(event.robot) == "ugv" \
                else next(k for k in robots if robot_type(k) == "ugv")
            job.on_event(event, robots[name])
        if not event.message:
            return
        level: Level = "info"
        if isinstance(event, LandmarkFound):
            level = "success"
        elif isinstance(event, TaskFinished):
            level = "success" if event.result.success else "error"
        small = {k: v for k, v in event.data().items() if k not in ("robot", "task", "kind")
                 and (isinstance(v, str | int | float | bool) or v is None)}
        kind = "start" if isinstance(event, PlanStarted) else event.kind.value  # "plan": ours
        self.events.append(kind, event.message, level=level, sim_time=self.runtime.now(),
                           robot=event.robot, task=event.task, **small)

    # ------------------------------------------------------------------ modes and trials
    def set_mode(self, mode: str) -> None:
        if mode not in CONDITIONS:
            raise RefusalError(f"unknown mode {mode!r}: one of {', '.join(CONDITIONS)}")
        if mode == self.mode:
            return
        if self.busy:
            raise RefusalError("a plan is running: wait for it or STOP before changing mode")
        self.mode = mode
        self.manual.allow(MANUAL_ROBOTS[mode], MANUAL_REASON[mode])
        self.events.append("mode", f"Control mode: {CONDITION_NAMES[mode]}.", mode=mode)

    def trial_start(self, condition: str, participant: str = "") -> dict[str, Any]:
        self.set_mode(condition)
        numbers = sorted(m.number for m in self.world.landmarks)
        target = None
        if numbers:  # the paper assigns each trial's digit at random: seeded per trial here
            rng = np.random.default_rng([self.seed, self.trials.count + 1])
            target = int(rng.choice(numbers))
        trial = self.trials.start(condition, target=target, participant=participant,
                                  sim_time=self.runtime.now())
        what = f": find number {target} and bring the UGV there" if target else ""
        self.events.append("trial", f"Trial #{trial.trial} started, "
                           f"{CONDITION_NAMES[condition]}{what}.", trial=trial.to_dict())
        return self.trial_state()  # type: ignore[return-value]

    def trial_finish(self, success: bool, reason: str = "") -> dict[str, Any]:
        trial = self.trials.finish(success, reason=reason, sim_time=self.runtime.now())
        verdict = "completed" if success else f"ended ({reason or 'not completed'})"
        self.events.append("trial", f"Trial #{trial.trial} {verdict} in "
                           f"{trial.completion_s:.1f} s. Please score it.",
                           level="success" if success else "warning", trial=trial.to_dict())
        return self.trial_state()  # type: ignore[return-value]

    def trial_answer(self, self_evaluation: Any, consumption: Any) -> dict[str, Any]:
        trial = self.trials.answer(self_evaluation, consumption)
        self.events.append("trial", f"Trial #{trial.trial} scored: self-evaluation "
                           f"{trial.self_evaluation}/10, consumption {trial.consumption}/10; "
                           f"saved to {self.trials.path}.", trial=trial.to_dict())
        return trial.to_dict()

    def trial_state(self) -> dict[str, Any] | None:
        trial = self.trials.current
        if trial is None:
            return None
        out = trial.to_dict()
        out.update(running=trial.success is None, elapsed=self.trials.elapsed() or 0.0,
                   condition_name=CONDITION_NAMES[trial.condition],
                   awaiting_answers=trial.success is not None)
        return out

    def _ticker(self) -> None:
        failed = False
        while not self._closed.wait(TICK):
            try:
                self._tick()
            except Exception as exc:  # keep ticking (dead-man!); say it once
                if not failed:
                    self.events.append("error", f"live update failed: {exc!r}", level="error")
                failed = True

    def _tick(self) -> None:
        """Dead-man timer, the robots' map between plans, progress, slow-planning notice,
        stop races, trial completion."""
        self.manual.tick()
        self.runtime.tick()
        for robot, stop in self.runtime.newly_halted():
            where = f"({stop['x']:.2f}, {stop['y']:.2f}" + \
                (f", {stop['z']:.2f})" if robot == "uav" else ")")
            verb = "holding" if robot == "uav" else "halted"
            figures: dict[str, Any] = {k: round(v, 3) for k, v in stop.items()}
            self.events.append("halted", f"{robot.upper()} {verb} at {where}, "
                               f"{stop['distance']:.2f} m and {stop['seconds']:.1f} s after the "
                               "stop.", sim_time=self.runtime.now(), robot=robot, **figures)
        job = self._current
        if job is not None:
            job.track(self.runtime.robots())
        if job is not None and job.plan is None and not job.noted and not job.cancelled \
                and time.monotonic() - job.started > SLOW_PLANNING:
            job.noted = True
            self.events.append("planning", f"Working out the plan with the language model "
                               f"({self.backend_name}); type stop to cancel.")
        if job is not None and job.cancelled and self.runtime.dispatcher.running is not None:
            self.runtime.stop()  # a stop that raced the plan's start: stop it again
        self.check_trial(self.runtime.robots())

    def check_trial(self, robots: dict[str, dict[str, Any]]) -> bool:
        """Finish the running trial if the UGV is within reach of its digit; True if it did."""
        trial = self.trials.current
        if trial is None or trial.success is not None or trial.target is None:
            return False
        mark = self.world.landmark(trial.target)
        if not any(robot_type(n) == "ugv" and np.hypot(r["x"] - mark.x, r["y"] - mark.y)
                   <= TRIAL_REACH_RADIUS for n, r in robots.items()):  # any UGV of a fleet
            return False
        try:
            self.trial_finish(True, f"UGV reached number {trial.target}")
        except RefusalError:  # finished by the operator meanwhile
            return False
        return True

    # ------------------------------------------------------------------ views
    def world_dict(self) -> dict[str, Any]:
        return self.world.to_dict()

    def state(self) -> dict[str, Any]:
        """The live state the dashboard draws and the console's status bar shows."""
        with self._cond:
            job, queue = self._current, [j.command for j in self._queue]
        robots = self.runtime.robots()
        current = None
        if job is not None and job.plan is not None and job.index:
            current = {"command": job.command, "task": job.task, "index": job.index,
                       "total": len(job.plan.tasks), "searching": job.searching,
                       "progress": job.progress,
                       "route": job.route if job.searching else None,
                       "route_next": job.route_next}
        active = dict(self.runtime.dispatcher.active)  # each robot's task now (a fleet: many)
        for name, robot in robots.items():
            manual = self.manual.latest.get(name)
            if robot["state"] in ("braking", "halted"):  # after STOP, from its odometry
                continue
            if current and name in active:
                robot["state"] = active[name].task
            elif manual is not None and not manual.is_zero:
                robot["state"] = "manual"
        return {
            "t": self.runtime.now(), "realtime_factor": self.realtime_factor,
            "mode": self.mode, "busy": job is not None or bool(queue), "queue": queue,
            "planning": job is not None and job.plan is None,
            "current": current, "robots": robots, "truth": self.runtime.truth(),
            "landmarks": [m.to_dict() for m in self.runtime.landmarks.all()],
            "path": self.runtime.planned_path(), "grid": self.runtime.grid_meta(),
            "detections": self.runtime.detections(), "camera": self.runtime.has_camera(),
            # a fleet: every UGV's path and map, every UAV's route, every robot's camera
            "paths": self.runtime.planned_paths(), "grids": self.runtime.grids_meta(),
            "routes": self.runtime.search_routes(), "cameras": self.runtime.cameras(),
            "detections_by": self.runtime.detections_by_robot(),
            "trial": self.trial_state(),
            # the types the operator may drive, and the robots of each (a fleet: pads pick one)
            "manual": {"allowed": sorted(self.manual.allowed),
                       "robots": {kind: [n for n in robots if robot_type(n) == kind]
                                  for kind in ("uav", "ugv")}},
        }

    def camera_jpeg(self, robot: str | None = None) -> bytes | None:
        """A robot's camera view (the first UAV's unless ``robot`` names another); in
        Participant Control without the detector's help. An unknown robot: RefusalError."""
        return self.runtime.camera_jpeg(detect=self.mode != "participant", robot=robot)

    def grid_png(self, robot: str | None = None) -> bytes | None:
        """A UGV's map (the first UGV's unless ``robot`` names another)."""
        return self.runtime.grid_png(robot)
