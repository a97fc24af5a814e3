"""``run_plan``: a plan carried out on robots opened for a site (``multibot run``, the bench).

Opens the named robot backend (``multibot.app.robots``) for the world, runs the plan through
the dispatcher (multibot/core/dispatch.py) and reports what happened in the shape of
``multibot run --json`` (shared/CONTRACT.md).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from multibot.app.robots import DEFAULT_ROBOTS, open_robots
from multibot.core.dispatch import Dispatcher
from multibot.domain.competency import default_library
from multibot.domain.landmarks import LandmarkLibrary
from multibot.domain.tasks import Plan, TaskStatus
from multibot.robots.events import MissionEvent
from multibot.robots.interface import RobotBackend
from multibot.robots.layer import Detector

Hook = Callable[[RobotBackend, Dispatcher], Any]


@dataclass
class Outcome:
    """What one run of a plan did (JSON of ``multibot run``, plus bench-only fields)."""

    plan: Plan
    success: bool
    reason: str
    results: list[dict[str, Any]]
    sim_seconds: float
    wall_seconds: float
    final: dict[str, dict[str, float]]
    collisions: int = 0
    landmarks: dict[str, Any] = field(default_factory=dict)
    extra: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"success": self.success, "reason": self.reason, "plan": self.plan.to_dict(),
                "results": self.results, "sim_seconds": round(self.sim_seconds, 3),
                "wall_seconds": round(self.wall_seconds, 3), "final": self.final,
                "collisions": self.collisions, "landmarks": self.landmarks}


def run_plan(plan: Plan, world: Any, *, seed: int = 0, robots: str = DEFAULT_ROBOTS,
             on_event: Callable[[MissionEvent], None] | None = None,
             realtime_factor: float | None = None, setup: Hook | None = None,
             score: Hook | None = None, detector: Detector | None = None) -> Outcome:
    """Execute ``plan`` on the robots of backend ``robots`` opened for ``world``;
    ``setup(backend, dispatcher)`` before, ``score(backend, dispatcher)`` after (bench only).
    ``final`` holds the true poses where the backend knows them, else the robot layer's own."""
    wall, cpu = time.perf_counter(), time.process_time()
    backend = open_robots(robots, world, seed=seed, realtime_factor=realtime_factor)
    team = backend.team
    landmarks = LandmarkLibrary()
    site = world.site  # the site, not the competency library, decides the arena
    library = default_library().for_site(site).for_fleet(team.robots)
    dispatcher = Dispatcher(team, library, landmarks,
                            on_event=on_event, detector=detector, site=site)
    try:
        if setup is not None:
            setup(backend, dispatcher)
        t0 = team.clock.now()
        plan = dispatcher.vet(plan)  # a refusal, the planner's or a safety limit's: its error
        results = dispatcher.execute(plan)
        extra = score(backend, dispatcher) if score is not None else {}
        poses = backend.truth() or dispatcher.poses()
        # collision events, summed over the robots (a contact of two robots counts for each)
        collisions = sum(robot.status().collisions for robot in team.robots.values())
        seconds = team.clock.now() - t0
    finally:
        dispatcher.close()
        backend.close()
    out = [r.to_dict() for r in results]
    for task in plan.tasks[len(results):]:
        why = plan.error or "not run: an earlier task did not succeed"
        out.append({"robot": task.robot, "task": task.task, "success": False,
                    "status": "refused" if plan.error else "skipped", "reason": why})
    ok = plan.error is None and bool(plan.tasks) and len(results) == len(plan.tasks) and \
        all(r.success for r in results)
    reason = plan.error or next((r.reason for r in results if not r.success and
                                 r.status is not TaskStatus.SKIPPED), "")
    if not plan.tasks and not reason:
        reason = "the plan has no tasks"
    final = {name: {"x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3),
                    "yaw": round(p.yaw, 4)} for name, p in poses.items()}
    extra["cpu_seconds"] = time.process_time() - cpu
    return Outcome(plan, ok, reason, out, seconds, time.perf_counter() - wall, final,
                   collisions, landmarks.to_dict(), extra)
