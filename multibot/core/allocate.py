"""Task allocation: a task for a robot type (``uav``) in a fleet with several robots of that
type goes to the capable robot that can finish it soonest (issue 11, shared/CONTRACT.md).

A greedy list schedule over the plan in order: each robot is free from the estimated end of the
tasks it already has in the plan (and busy robots, those running another plan, from much later);
a task starts when its dependencies (``after``) end and its robot is free; it takes its travel
from where the robot will be (straight line at the type's cruise speed, a detour factor for
ground robots) plus a fixed part per task. The robot with the earliest estimated end wins; a
tie goes to the first name. The plan keeps the choice and its reason (``Plan.assigned``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

from multibot.domain.competency import CompetencyLibrary
from multibot.domain.fleet import robot_type
from multibot.domain.tasks import Plan, Task

Point = tuple[float, float]
DETOUR = {"aerial": 1.0, "ground": 1.3}  # path length / straight line
FIXED = {"takeoff": 3.0, "searchNum": 30.0}  # [s] a task's own time beyond travel
BUSY = 1e6  # [s] a robot running another plan is free this late


@dataclass
class _Robot:
    name: str
    at: Point | None  # where it will be, None if unknown
    free: float = 0.0  # [s] estimated end of its tasks so far


def _target(task: Task, landmark: Callable[[int], Point | None],
            robots: dict[str, _Robot]) -> Point | None:
    p = task.params
    if "x" in p and "y" in p:
        return float(p["x"]), float(p["y"])
    if "number" in p:
        return landmark(int(p["number"]))
    if task.task == "goToUavLoc":
        uavs = [r.at for n, r in robots.items() if robot_type(n) == "uav" and r.at]
        return uavs[0] if len(uavs) == 1 else None
    return None


def _finish(robot: _Robot, ready: float, goal: Point | None, speed: float,
            fixed: float) -> tuple[float, float]:
    """When ``robot`` would end a task that may start at ``ready`` [s] and takes it to
    ``goal`` at ``speed`` [m/s], plus ``fixed`` [s]; and the travel part [s]."""
    start = max(ready, robot.free)
    travel = 0.0 if goal is None or robot.at is None else math.dist(robot.at, goal) / speed
    return start + travel + fixed, travel


def allocate(plan: Plan, library: CompetencyLibrary, names: list[str],
             pose: Callable[[str], Point | None], landmark: Callable[[int], Point | None],
             busy: frozenset[str] = frozenset()) -> Plan:
    """``plan`` with every task for a robot type that has several robots given to one of them;
    the plan itself when no task needs a choice."""
    robots = {n: _Robot(n, pose(n), BUSY if n in busy else 0.0) for n in names}
    by_type: dict[str, list[str]] = {}
    for n in names:
        by_type.setdefault(robot_type(n), []).append(n)
    ends: list[float] = []
    tasks: list[Task] = []
    notes: list[str] = []
    for i, task in enumerate(plan.tasks):
        waits = plan.waits_for(i)
        ready = max((ends[j] for j in waits), default=0.0)
        kind = task.robot
        spec = library.robots.get(robot_type(kind))
        candidates = [kind] if kind in robots else by_type.get(kind, [])
        if spec is None or not candidates:
            tasks.append(task)
            ends.append(ready)
            continue
        speed = max(spec.limits.speed_max, 0.1) / DETOUR[spec.kind]
        goal = _target(task, landmark, robots)
        fixed = FIXED.get(task.task, 1.0)
        best = min(candidates, key=lambda n: (_finish(robots[n], ready, goal, speed, fixed)[0], n))
        end, travel = _finish(robots[best], ready, goal, speed, fixed)
        if best != kind:
            idle = "idle" if robots[best].free <= ready else "free soonest"
            notes.append(f"task {i + 1} ({task}) -> {best}: {idle}, done soonest "
                         f"(~{end - ready:.0f} s, {travel:.0f} s of it travel)")
            task = replace(task, robot=best)
        robots[best].free = end
        if goal is not None:
            robots[best].at = goal
        tasks.append(task)
        ends.append(end)
    if not notes:
        return plan
    return replace(plan, tasks=tuple(tasks), assigned=plan.assigned + tuple(notes))
