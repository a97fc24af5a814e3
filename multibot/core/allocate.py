"""Task allocation: a task for a robot type (``uav``) in a fleet with several robots of that
type goes to the capable robot that can finish it soonest (issue 11, shared/CONTRACT.md).

A greedy list schedule over the plan in order: each robot is free from the estimated end of the
tasks it already has in the plan (and busy robots, those running another plan, from much later);
a task starts when its dependencies (``after``) end and its robot is free; it takes its travel
from where the robot will be (straight line at the type's cruise speed, a detour factor for
ground robots) plus a fixed part per task. The robot with the earliest estimated end wins; a
tie goes to the first name. The plan keeps the choice and its reason (``Plan.assigned``).

"A car goes to 1,1, then the car goes to the number 3" is one car: tasks that name the same type
and no robot form a chain when each waits (directly or through others) for the one before
(``chains``); the whole chain goes to one robot, the one that would end the *whole chain*
soonest (its first task's end plus each further task's travel and fixed part, from where the one
before leaves it). After a first task with a goal the rest costs every candidate the same, so
this is the robot best for the first task; it differs where the first task has no goal ("the
drone takes off, then it searches for 5": the drone nearest 5) or a robot is free later.
A task has at most one successor in a chain: of two tasks for the type that wait for the same
one at the same time ("a drone takes off, then it searches for 3 while a drone searches for
5"), the first continues the chain and the second is allocated on its own, as are branches that
wait for nothing ("both drones", "while", split searches); named robots (``uav2``) are never
part of a chain.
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


def _ancestors(plan: Plan) -> list[set[int]]:
    """For each task, every task it waits for, directly or not (bad indices ignored: the robot
    layer refuses them)."""
    out: list[set[int]] = []
    for i in range(len(plan.tasks)):
        seen: set[int] = set()
        for j in plan.waits_for(i):
            if isinstance(j, int) and 0 <= j < i:
                seen |= {j} | out[j]
        out.append(seen)
    return out


def chains(plan: Plan, names: list[str]) -> dict[int, int]:
    """Task index -> the index of the task whose robot it continues: the latest task it waits
    for (directly or not) that names the same type and no robot, unless another task continues
    that one already. Tasks naming a robot of ``names`` are never in a chain."""
    ancestors = _ancestors(plan)
    parent: dict[int, int] = {}
    for i, task in enumerate(plan.tasks):
        if task.robot in names:
            continue
        same = [j for j in ancestors[i] if plan.tasks[j].robot == task.robot]
        if same and max(same) not in parent.values():
            parent[i] = max(same)
    return parent


def allocate(plan: Plan, library: CompetencyLibrary, names: list[str],
             pose: Callable[[str], Point | None], landmark: Callable[[int], Point | None],
             busy: frozenset[str] = frozenset()) -> Plan:
    """``plan`` with every task for a robot type that has several robots given to one of them;
    the plan itself when no task needs a choice."""
    robots = {n: _Robot(n, pose(n), BUSY if n in busy else 0.0) for n in names}
    parent = chains(plan, names)
    members: dict[int, list[int]] = {}  # chain head -> the chain's later tasks, in order
    for i in sorted(parent):
        head = parent[i]
        while head in parent:
            head = parent[head]
        members.setdefault(head, []).append(i)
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
        later = [plan.tasks[k] for k in members.get(i, [])]
        if i in parent:  # the chain's robot
            best = tasks[parent[i]].robot
        else:
            best = min(candidates, key=lambda n: (
                _chain_end(robots[n], ready, goal, later, landmark, robots, speed, fixed), n))
        end, travel = _finish(robots[best], ready, goal, speed, fixed)
        if best != kind:
            notes.append(_note(i, task, best, robots[best].free <= ready, end - ready, travel,
                               parent.get(i), len(later)))
            task = replace(task, robot=best)
        robots[best].free = end
        if goal is not None:
            robots[best].at = goal
        tasks.append(task)
        ends.append(end)
    if not notes:
        return plan
    return replace(plan, tasks=tuple(tasks), assigned=plan.assigned + tuple(notes))


def _chain_end(robot: _Robot, ready: float, goal: Point | None, later: list[Task],
               landmark: Callable[[int], Point | None], robots: dict[str, _Robot],
               speed: float, fixed: float) -> float:
    """When ``robot`` would end a task (as ``_finish``) and then the chain's ``later`` tasks,
    each from where the one before leaves it (waits for other robots left out: the same for
    every candidate)."""
    end = _finish(robot, ready, goal, speed, fixed)[0]
    at = goal if goal is not None else robot.at
    for task in later:
        nxt = _target(task, landmark, robots)
        if nxt is not None and at is not None:
            end += math.dist(at, nxt) / speed
        at = nxt if nxt is not None else at
        end += FIXED.get(task.task, 1.0)
    return end


def _note(i: int, task: Task, robot: str, idle: bool, took: float, travel: float,
          parent: int | None, later: int) -> str:
    """The line ``Plan.assigned`` keeps for task ``i``'s choice."""
    if parent is not None:
        return f"task {i + 1} ({task}) -> {robot}: the same {task.robot} as task {parent + 1}"
    state = "idle" if idle else "free soonest"
    chain = f", with the {later} task(s) after it for the same {task.robot}" if later else ""
    return (f"task {i + 1} ({task}) -> {robot}: {state}, done soonest{chain} "
            f"(~{took:.0f} s, {travel:.0f} s of it travel)")
