"""``multibot run ... --robots ros2``: the same robot layer and dispatcher as in the built-in
simulator, on the ``ros2`` backend; the outcome is the same JSON object (``final`` holds the
robots' own estimates, since real robots have no ground truth; ``collisions`` counts bumper
contacts)."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from multibot.app.mission import Outcome
from multibot.domain.competency import default_library
from multibot.domain.errors import RobotLostError
from multibot.domain.landmarks import LandmarkLibrary
from multibot.domain.tasks import Plan
from multibot.robots.layer import LayerConfig
from multibot.ros.backend import Ros2Backend
from multibot.ros.config import Ros2Settings


def run_over_ros(plan: Plan, *, settings: Ros2Settings | None = None,
                 on_event: Callable[[Any], None] | None = None,
                 record: str | Path | None = None,
                 robots: Iterable[str] | None = None) -> Outcome:
    """Execute ``plan`` on the robots found over ROS 2 / MAVLink (``robots``: the fleet's names,
    default ``uav`` and ``ugv``). A team that is not there (or falls silent) gives a failed
    outcome with the reason, never a hang."""
    from multibot.core.dispatch import Dispatcher

    wall = time.perf_counter()
    try:
        backend = Ros2Backend(settings, robots)
    except OSError as exc:  # e.g. the MAVLink port is taken by another client
        return Outcome(plan, False, f"robots not reachable: {exc}", [], 0.0,
                       time.perf_counter() - wall, {}, 0, {}, {})
    recorder = None
    landmarks = LandmarkLibrary()
    results: list[Any] = []
    t0 = t1 = 0.0
    reason = ""
    try:
        try:
            backend.connect()
        except RobotLostError as exc:
            reason = f"robots not found: {exc.reason}"
        if not reason:
            events = on_event
            if record is not None:
                from multibot.ros.record import Recorder

                recorder = Recorder(backend.runtime, record, now=backend.clock.now,
                                    uav_odometry={n: u.odometry for n, u in backend.uavs.items()})

                def events(event: Any) -> None:
                    recorder.event(event, backend.clock.now())
                    if on_event is not None:
                        on_event(event)

            library = default_library().for_fleet(backend.team.robots)
            dispatcher = Dispatcher(backend.team, library, landmarks, on_event=events,
                                    config=LayerConfig(sync_detection=False))
            try:
                t0 = backend.clock.now()
                results = dispatcher.execute(plan)
                t1 = _now(backend, t0)
                final = _final(dispatcher)
            finally:
                dispatcher.close()
        else:
            final = {}
        collisions = backend.collisions
    finally:
        if recorder is not None:
            recorder.close()
        backend.close()
    out = [r.to_dict() for r in results]
    for task in plan.tasks[len(results):]:
        out.append({"robot": task.robot, "task": task.task, "success": False,
                    "status": "skipped", "reason": "not run: an earlier task did not succeed"})
    ok = not reason and plan.error is None and bool(plan.tasks) and \
        len(results) == len(plan.tasks) and all(r.success for r in results)
    reason = reason or plan.error or next((r.reason for r in results if not r.success), "")
    if not plan.tasks and not reason:
        reason = "the plan has no tasks"
    return Outcome(plan, ok, reason, out, t1 - t0, time.perf_counter() - wall, final,
                   collisions, landmarks.to_dict(), {})


def _now(backend: Ros2Backend, fallback: float) -> float:
    try:
        return backend.clock.now()
    except RobotLostError:  # the clock's source is gone: the last time known
        return fallback


def _final(dispatcher: Any) -> dict[str, dict[str, float]]:
    """The robots' own estimates (the UGV's SLAM pose, the UAV's state estimate)."""
    try:
        poses = dispatcher.poses()
    except RobotLostError:  # never heard from: no estimate to give
        return {}
    return {name: {"x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3),
                   "yaw": round(p.yaw, 4)} for name, p in poses.items()}
