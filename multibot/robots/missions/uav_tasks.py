"""UAV tasks (paper Figure 7): ``takeoff``, ``goToPoint``, ``searchNum``; and ``land``,
``returnToStart`` (PX4's RTL) and ``hold`` (hover for N seconds).

Each checks its outcome against the UAV's own state estimate and flight mode. A UAV asked to fly
while landed takes off by itself (to the task's altitude, or the default one).
"""

from __future__ import annotations

import math
from typing import Any

from multibot.robots.control.state import NavState
from multibot.robots.interface import FlightMode
from multibot.robots.missions.base import TaskFailed, TaskHandler, ensure_flying, run_until
from multibot.robots.missions.search import search_for

POSITION_TOLERANCE = 0.3  # [m]


class Takeoff(TaskHandler):
    robot = "uav"
    task = "takeoff"
    timeout = 60.0

    def run(self) -> dict[str, Any]:
        layer, uav = self.layer, self.layer.pilot(self.name)
        if "altitude" in self.params:
            alt = float(self.params["altitude"])
        elif uav.flying():  # "take off" in the air: stay at this altitude (within limits)
            z = uav.odometry().pose.z
            alt = min(max(z, layer.limits.altitude_min), layer.limits.altitude_max)
        else:
            alt = layer.altitude_for(self.name, layer.config.uav.default_altitude)
        layer.limits.check_altitude(alt)
        with layer.control(self.name):
            uav.begin_takeoff(alt)
        run_until(layer, uav.step_takeoff, self.deadline(), "take-off", self.name)
        odom, status = uav.odometry(), uav.driver.status()
        if status.mode != FlightMode.FLYING or abs(odom.pose.z - alt) > POSITION_TOLERANCE:
            raise TaskFailed(f"the UAV is {status.mode} at {odom.pose.z:.2f} m, not flying at "
                             f"{alt:g} m")
        return {"z": round(odom.pose.z, 3)}


class GoToPoint(TaskHandler):
    robot = "uav"
    task = "goToPoint"
    timeout = 120.0

    def run(self) -> dict[str, Any]:
        layer, uav = self.layer, self.layer.pilot(self.name)
        x, y = float(self.params["x"]), float(self.params["y"])
        deadline = self.deadline()
        z_param = self.params.get("z")
        if z_param is not None:
            z = float(z_param)
        elif uav.flying():
            z = max(layer.limits.altitude_min, uav.odometry().pose.z)
        else:
            z = layer.altitude_for(self.name, layer.config.uav.default_altitude)
        layer.limits.check_point(self.name, x, y)
        layer.limits.check_altitude(z)
        ensure_flying(layer, uav, deadline, z)
        with layer.control(self.name):
            uav.begin_goto(x, y, z)
        run_until(layer, uav.step_goto, deadline, f"flying to ({x:g}, {y:g}, {z:g})", self.name)
        p = uav.odometry().pose
        err = math.dist((p.x, p.y, p.z), (x, y, z))
        if err > POSITION_TOLERANCE:
            raise TaskFailed(f"the UAV stopped {err:.2f} m from ({x:g}, {y:g}, {z:g})")
        return {"x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3)}


class SearchNum(TaskHandler):
    robot = "uav"
    task = "searchNum"
    timeout = 200.0

    def run(self) -> dict[str, Any]:
        return search_for(self.layer, self.layer.pilot(self.name), int(self.params["number"]),
                          part=self.part, partners=self.partners)


def _wait_landed(layer: Any, uav: Any, deadline: float) -> None:
    """Until the UAV's own state says landed (or ``deadline`` [s]: TaskFailed)."""
    run_until(layer, lambda: NavState.ARRIVED if uav.landed() else NavState.RUNNING,
              deadline, "landing", uav.driver.name)


class Land(TaskHandler):
    """Land where the UAV is (the flight controller's land mode)."""

    robot = "uav"
    task = "land"
    timeout = 60.0

    def run(self) -> dict[str, Any]:
        layer, uav = self.layer, self.layer.pilot(self.name)
        if not uav.landed():
            with layer.control(self.name):
                uav.land()
            _wait_landed(layer, uav, self.deadline())
        p = uav.odometry().pose
        return {"x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3)}


RTL_ALTITUDE = 5.0  # [m] lowest altitude of the return leg (PX4's RTL_RETURN_ALT, scaled)


class ReturnToStart(TaskHandler):
    """PX4's RTL: climb to a safe altitude, fly to the start (home) point, land there."""

    robot = "uav"
    task = "returnToStart"
    timeout = 180.0

    def run(self) -> dict[str, Any]:
        layer, uav, me = self.layer, self.layer.pilot(self.name), self.name
        hx, hy = layer.start[me]
        deadline = self.deadline()
        p = uav.odometry().pose
        if uav.landed() and math.hypot(p.x - hx, p.y - hy) <= POSITION_TOLERANCE:
            return {"x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3)}
        alt = min(layer.limits.altitude_max, max(layer.altitude_for(me, RTL_ALTITUDE), p.z))
        layer.limits.check_altitude(alt)
        ensure_flying(layer, uav, deadline, alt)
        p = uav.odometry().pose
        for goal, what in (((p.x, p.y, alt), f"climbing to {alt:g} m"),
                           ((hx, hy, alt), f"flying home to ({hx:g}, {hy:g})")):
            with layer.control(me):
                uav.begin_goto(*goal)
            run_until(layer, uav.step_goto, deadline, what, me)
        with layer.control(me):
            uav.land()
        _wait_landed(layer, uav, deadline)
        p = uav.odometry().pose
        err = math.hypot(p.x - hx, p.y - hy)
        if err > POSITION_TOLERANCE:
            raise TaskFailed(f"the UAV landed {err:.2f} m from its start ({hx:g}, {hy:g})")
        return {"x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3)}


def hold_for(layer: Any, seconds: float, halt: Any, robot: str) -> None:
    """``halt()`` once, then let ``seconds`` pass on the robots' clock (pre-emptible, also by
    stopping ``robot``)."""
    end = layer.now() + seconds
    with layer.control(robot):
        halt()
    while layer.now() < end:
        with layer.control(robot):
            pass
        layer.sleep(min(layer.config.dt, max(end - layer.now(), 1e-3)))


class Hold(TaskHandler):
    """Hover where the UAV is (or stay on the ground) for ``seconds``."""

    robot = "uav"
    task = "hold"
    timeout = 700.0

    def run(self) -> dict[str, Any]:
        layer, uav = self.layer, self.layer.pilot(self.name)
        hold_for(layer, float(self.params["seconds"]),
                 lambda: None if uav.landed() else uav.hold(), self.name)
        p = uav.odometry().pose
        return {"x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3)}
