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
        layer = self.layer
        if "altitude" in self.params:
            alt = float(self.params["altitude"])
        elif layer.uav.flying():  # "take off" in the air: stay at this altitude (within limits)
            z = layer.uav.odometry().pose.z
            alt = min(max(z, layer.limits.altitude_min), layer.limits.altitude_max)
        else:
            alt = layer.config.uav.default_altitude
        layer.limits.check_altitude(alt)
        with layer.control():
            layer.uav.begin_takeoff(alt)
        run_until(layer, layer.uav.step_takeoff, self.deadline(), "take-off")
        odom, status = layer.uav.odometry(), layer.team.uav.status()
        if status.mode != FlightMode.FLYING or abs(odom.pose.z - alt) > POSITION_TOLERANCE:
            raise TaskFailed(f"the UAV is {status.mode} at {odom.pose.z:.2f} m, not flying at "
                             f"{alt:g} m")
        return {"z": round(odom.pose.z, 3)}


class GoToPoint(TaskHandler):
    robot = "uav"
    task = "goToPoint"
    timeout = 120.0

    def run(self) -> dict[str, Any]:
        layer = self.layer
        x, y = float(self.params["x"]), float(self.params["y"])
        deadline = self.deadline()
        z_param = self.params.get("z")
        if z_param is not None:
            z = float(z_param)
        elif layer.uav.flying():
            z = max(layer.limits.altitude_min, layer.uav.odometry().pose.z)
        else:
            z = layer.config.uav.default_altitude
        layer.limits.check_point("uav", x, y)
        layer.limits.check_altitude(z)
        ensure_flying(layer, deadline, z)
        with layer.control():
            layer.uav.begin_goto(x, y, z)
        run_until(layer, layer.uav.step_goto, deadline, f"flying to ({x:g}, {y:g}, {z:g})")
        p = layer.uav.odometry().pose
        err = math.dist((p.x, p.y, p.z), (x, y, z))
        if err > POSITION_TOLERANCE:
            raise TaskFailed(f"the UAV stopped {err:.2f} m from ({x:g}, {y:g}, {z:g})")
        return {"x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3)}


class SearchNum(TaskHandler):
    robot = "uav"
    task = "searchNum"
    timeout = 200.0

    def run(self) -> dict[str, Any]:
        return search_for(self.layer, int(self.params["number"]))


def _wait_landed(layer: Any, deadline: float) -> None:
    """Until the UAV's own state says landed (or ``deadline`` [s]: TaskFailed)."""
    run_until(layer, lambda: NavState.ARRIVED if layer.uav.landed() else NavState.RUNNING,
              deadline, "landing")


class Land(TaskHandler):
    """Land where the UAV is (the flight controller's land mode)."""

    robot = "uav"
    task = "land"
    timeout = 60.0

    def run(self) -> dict[str, Any]:
        layer = self.layer
        if not layer.uav.landed():
            with layer.control():
                layer.uav.land()
            _wait_landed(layer, self.deadline())
        p = layer.uav.odometry().pose
        return {"x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3)}


RTL_ALTITUDE = 5.0  # [m] lowest altitude of the return leg (PX4's RTL_RETURN_ALT, scaled)


class ReturnToStart(TaskHandler):
    """PX4's RTL: climb to a safe altitude, fly to the start (home) point, land there."""

    robot = "uav"
    task = "returnToStart"
    timeout = 180.0

    def run(self) -> dict[str, Any]:
        layer = self.layer
        hx, hy = layer.start["uav"]
        deadline = self.deadline()
        p = layer.uav.odometry().pose
        if layer.uav.landed() and math.hypot(p.x - hx, p.y - hy) <= POSITION_TOLERANCE:
            return {"x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3)}
        alt = min(layer.limits.altitude_max, max(RTL_ALTITUDE, p.z))
        layer.limits.check_altitude(alt)
        ensure_flying(layer, deadline, alt)
        p = layer.uav.odometry().pose
        for goal, what in (((p.x, p.y, alt), f"climbing to {alt:g} m"),
                           ((hx, hy, alt), f"flying home to ({hx:g}, {hy:g})")):
            with layer.control():
                layer.uav.begin_goto(*goal)
            run_until(layer, layer.uav.step_goto, deadline, what)
        with layer.control():
            layer.uav.land()
        _wait_landed(layer, deadline)
        p = layer.uav.odometry().pose
        err = math.hypot(p.x - hx, p.y - hy)
        if err > POSITION_TOLERANCE:
            raise TaskFailed(f"the UAV landed {err:.2f} m from its start ({hx:g}, {hy:g})")
        return {"x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3)}


def hold_for(layer: Any, seconds: float, halt: Any) -> None:
    """``halt()`` once, then let ``seconds`` pass on the robots' clock (pre-emptible)."""
    end = layer.now() + seconds
    with layer.control():
        halt()
    while layer.now() < end:
        with layer.control():
            pass
        layer.sleep(min(layer.config.dt, max(end - layer.now(), 1e-3)))


class Hold(TaskHandler):
    """Hover where the UAV is (or stay on the ground) for ``seconds``."""

    robot = "uav"
    task = "hold"
    timeout = 700.0

    def run(self) -> dict[str, Any]:
        layer = self.layer
        hold_for(layer, float(self.params["seconds"]),
                 lambda: None if layer.uav.landed() else layer.uav.hold())
        p = layer.uav.odometry().pose
        return {"x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3)}
