"""UGV tasks (paper Figure 7): ``goPosition``, ``goToUavLoc``, ``goToNum``; and ``returnToStart``
and ``hold`` (wait N seconds).

All three are "drive to a point" with Theta*-APF on the UGV's own map; they differ in where the
point comes from: the task code, the UAV's state estimate, or the shared landmark library (and, for
a digit nobody has found yet, a UAV search first, as the operator would want).
"""

from __future__ import annotations

import math
from typing import Any

from multibot.robots.control.state import NavState
from multibot.robots.control.uav import UavPilot
from multibot.robots.events import GoalProgress, PathPlanned
from multibot.robots.missions.base import TaskFailed, TaskHandler, run_until


def _points(path: Any) -> tuple[tuple[float, float], ...]:
    return tuple((float(p[0]), float(p[1])) for p in path)

ARRIVE_TOLERANCE = 0.3  # [m] the estimated pose must end this close to the goal


class _Drive(TaskHandler):
    """Shared driving loop of the UGV tasks."""

    robot = "ugv"

    def drive(self, goal: tuple[float, float], label: str) -> dict[str, Any]:
        layer, nav, me = self.layer, self.layer.navigator(self.name), self.name
        with layer.control(me):
            why = nav.goal_blocked(goal)
            if why is not None:
                raise TaskFailed(f"cannot drive to {label}: {why}")
            plan = nav.start(goal)
        if plan.path is None:
            raise TaskFailed(f"cannot drive to {label}: {plan.reason}")
        layer.emit(PathPlanned(robot=me, task=self.code.task, path=_points(plan.path)))
        shown = plan.path
        next_report = layer.now()

        def step() -> NavState:
            nonlocal shown, next_report
            state = nav.step(layer.now())
            if layer.now() >= next_report:  # progress for operator interfaces, 2 Hz
                next_report = layer.now() + 0.5
                p = nav.pose
                layer.emit(GoalProgress(robot=me, task=self.code.task, x=p.x, y=p.y,
                                        yaw=p.yaw,
                                        remaining=math.hypot(goal[0] - p.x, goal[1] - p.y)))
            if nav.path is not None and nav.path is not shown:
                shown = nav.path
                layer.emit(PathPlanned(robot=me, task=self.code.task, path=_points(shown),
                                       replans=nav.replans))
            return state

        try:
            run_until(layer, step, self.deadline(), f"driving to {label}", me)
        except TaskFailed as exc:
            if nav.enclosed(goal):
                raise TaskFailed(f"{label} is inside an obstacle: the map shows it walled off "
                                 "from the UGV") from None
            raise TaskFailed(f"{exc.reason}: {nav.reason}" if nav.reason else exc.reason) from None
        target = nav.target or goal
        pose = nav.pose
        err = math.hypot(pose.x - target[0], pose.y - target[1])
        if err > ARRIVE_TOLERANCE:
            raise TaskFailed(f"stopped {err:.2f} m from {label}")
        if target != goal and nav.behind_surface(target, goal):
            raise TaskFailed(f"{label} is inside an obstacle: the UGV stopped at its side, "
                             f"{math.dist(target, goal):.2f} m away")
        return {"x": round(pose.x, 3), "y": round(pose.y, 3),
                "offset": round(math.hypot(pose.x - goal[0], pose.y - goal[1]), 3)}


class GoPosition(_Drive):
    task = "goPosition"

    def run(self) -> dict[str, Any]:
        x, y = float(self.params["x"]), float(self.params["y"])
        return self.drive((x, y), f"({x:g}, {y:g})")


class GoToUavLoc(_Drive):
    task = "goToUavLoc"

    def _uav(self) -> UavPilot:
        """The UAV to drive under: the only one; in a fleet, the one flying nearest (the one
        that worked last, when none flies)."""
        layer = self.layer
        if len(layer.pilots) == 1:
            return layer.uav
        me = layer.navigator(self.name).pose
        flying = [p for p in layer.pilots.values() if p.flying()] or list(layer.pilots.values())
        return min(flying, key=lambda p: math.hypot(p.odometry().pose.x - me.x,
                                                    p.odometry().pose.y - me.y))

    def run(self) -> dict[str, Any]:
        uav = self._uav()
        p = uav.odometry().pose  # the UAV's own state estimate, shared
        try:
            self.layer.limits.check_point(self.name, p.x, p.y)
        except Exception as exc:
            raise TaskFailed(f"the point under the UAV is not reachable: {exc}") from None
        self.layer.say(f"Driving to the point under the UAV ({p.x:.2f}, {p.y:.2f}).",
                       robot=self.name, task=self.task)
        return self.drive((p.x, p.y), f"the point under the UAV ({p.x:.2f}, {p.y:.2f})")


class GoToNum(_Drive):
    task = "goToNum"

    def _free_uav(self) -> UavPilot:
        """The UAV that searches for a digit nobody has found: the only one; in a fleet, the
        nearest one no task drives (it is this task's until the search ends)."""
        layer = self.layer
        if len(layer.pilots) == 1:
            return layer.uav
        me = layer.navigator(self.name).pose
        with layer.lock:
            free = [p for n, p in layer.pilots.items() if n not in layer.busy]
            if not free:
                raise TaskFailed("every UAV is busy: none is free to search for the number")
            uav = min(free, key=lambda p: (math.hypot(p.odometry().pose.x - me.x,
                                                      p.odometry().pose.y - me.y)))
            layer.busy.add(uav.driver.name)
        return uav

    def run(self) -> dict[str, Any]:
        number = int(self.params["number"])
        mark = self.layer.landmarks.get(number)
        searched = False
        if mark is None:
            from multibot.robots.missions.search import search_for

            uav = self._free_uav()
            which = "the UAV" if len(self.layer.pilots) == 1 else uav.driver.name
            self.layer.say(f"The position of number {number} is not known yet; "
                           f"{which} searches for it first.", robot=self.name, task=self.task)
            try:
                search_for(self.layer, uav, number)
            finally:
                if len(self.layer.pilots) > 1:
                    with self.layer.lock:
                        self.layer.busy.discard(uav.driver.name)
            mark = self.layer.landmarks.get(number)
            searched = True
            if mark is None:
                raise TaskFailed(f"number {number} is not in the shared landmark library")
        data = self.drive((mark.x, mark.y), f"number {number} at ({mark.x:.2f}, {mark.y:.2f})")
        data["searched"] = searched
        return data


class ReturnToStart(_Drive):
    """Drive back to where the UGV started (its own estimate at the layer's start)."""

    task = "returnToStart"

    def run(self) -> dict[str, Any]:
        x, y = self.layer.start[self.name]
        return self.drive((x, y), f"the start ({x:.2f}, {y:.2f})")


class Hold(TaskHandler):
    """Stop and wait where the UGV is for ``seconds``."""

    robot = "ugv"
    task = "hold"
    timeout = 700.0

    def run(self) -> dict[str, Any]:
        from multibot.robots.missions.uav_tasks import hold_for

        nav = self.layer.navigator(self.name)
        hold_for(self.layer, float(self.params["seconds"]), nav.halt, self.name)
        return {"x": round(nav.pose.x, 3), "y": round(nav.pose.y, 3)}
