"""``multibot bench stop``: how far and how long each robot takes to stop, against physics.

Each robot is brought to full speed in the simulator, then stopped the way the operator's STOP
does it (``RobotLayer.preempt``). Measured on the simulator's ground truth: the distance from
where the stop came to where the robot is at rest, the time to standstill, and how far it moves
afterwards (``farthest`` from where the stop came, and how much of it the robot ``flown_back``:
a UAV that returns to where the stop came shows it there), against the
physical minimum ``v^2 / (2 a_max)`` and ``v / a_max`` for the vehicle's maximum deceleration
(the quadrotor: ``g tan(tilt_max)``; the UGV: its acceleration limit).
"""

from __future__ import annotations

import math
from typing import Any

from multibot.domain.competency import default_library
from multibot.domain.landmarks import LandmarkLibrary
from multibot.robots.layer import RobotLayer
from multibot.sim.drivers import sim_team
from multibot.sim.simulator import Simulator
from multibot.sim.world import WorldSpec

DT = 0.02  # [s] sampling period
REST_SPEED = 0.05  # [m/s] at rest below this
HOLD_AFTER = 5.0  # [s] watched after coming to rest
G = 9.81  # [m/s^2]


def _open_world() -> tuple[Simulator, RobotLayer]:
    world = WorldSpec(obstacles=())  # nothing in the way
    sim = Simulator(world, seed=0)
    layer = RobotLayer(sim_team(sim), default_library(), LandmarkLibrary())
    return sim, layer


def _speed(sim: Simulator, robot: str) -> float:
    """Horizontal speed [m/s] (ground truth)."""
    if robot == "uav":
        return math.hypot(sim.quad.vel[0], sim.quad.vel[1])
    return abs(sim.ugv.v)


def _watch_stop(sim: Simulator, layer: RobotLayer, robot: str, a_max: float) -> dict[str, Any]:
    clock = sim_team(sim).clock
    start = sim.truth()[robot]
    v0 = _speed(sim, robot)
    t0 = clock.now()
    layer.preempt("bench stop")
    rest = None
    decel, last, farthest = 0.0, v0, 0.0

    def away() -> float:
        p = sim.truth()[robot]
        return math.hypot(p.x - start.x, p.y - start.y)

    while clock.now() - t0 < 20.0:
        clock.sleep(DT)
        farthest = max(farthest, away())
        speed = _speed(sim, robot)
        decel, last = max(decel, (last - speed) / DT), speed
        if speed < REST_SPEED:
            rest = sim.truth()[robot]
            break
    t_rest = clock.now() - t0
    assert rest is not None, f"the {robot} did not come to rest"
    peak = 0.0
    while clock.now() - t0 - t_rest < HOLD_AFTER:
        clock.sleep(DT)
        p = sim.truth()[robot]
        peak = max(peak, math.hypot(p.x - rest.x, p.y - rest.y))
        farthest = max(farthest, away())
    end = sim.truth()[robot]
    return {
        "robot": robot, "speed": v0, "a_max": a_max,
        "stop_distance": math.hypot(rest.x - start.x, rest.y - start.y),
        "min_distance": v0 * v0 / (2 * a_max),
        "time_to_rest": t_rest, "min_time": v0 / a_max,
        "moved_after_rest": peak, "peak_deceleration": decel, "farthest": farthest,
        "flown_back": farthest - math.hypot(end.x - start.x, end.y - start.y),
        "altitude_change": end.z - rest.z,
    }


def uav_stop(speed: float = 4.0, altitude: float = 5.0) -> dict[str, Any]:
    """The UAV cruising east at ``speed`` [m/s] and ``altitude`` [m], then STOP."""
    sim, layer = _open_world()
    uav, clock = sim_team(sim).uav, sim_team(sim).clock
    uav.arm()
    uav.takeoff(altitude)
    while abs(sim.quad.pos[2] - altitude) > 0.05 or abs(sim.quad.vel[2]) > 0.05:
        clock.sleep(DT)
    while _speed(sim, "uav") < 0.98 * speed:
        uav.set_velocity(speed, 0.0, 0.0)
        clock.sleep(DT)
    for _ in range(25):  # half a second at a steady speed and attitude
        uav.set_velocity(speed, 0.0, 0.0)
        clock.sleep(DT)
    a_max = G * math.tan(sim.quad.p.tilt_max)
    return _watch_stop(sim, layer, "uav", a_max)


def ugv_stop(speed: float | None = None) -> dict[str, Any]:
    """The UGV driving east at ``speed`` [m/s] (its limit by default), then STOP."""
    sim, layer = _open_world()
    ugv, clock = sim_team(sim).ugv, sim_team(sim).clock
    speed = speed or layer.limits.ugv_speed_max
    while _speed(sim, "ugv") < 0.99 * speed:
        ugv.cmd_vel(speed, 0.0)
        clock.sleep(DT)
    return _watch_stop(sim, layer, "ugv", sim.ugv.p.accel_max)


def run_benchmark() -> list[dict[str, Any]]:
    return [uav_stop(), ugv_stop()]


def format_table(rows: list[dict[str, Any]]) -> str:
    lines = ["| robot | speed | stop distance | physical min v²/(2a) | time to rest | min v/a "
             "| a_max | peak deceleration | farthest | flown back |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['robot']} | {r['speed']:.2f} m/s | {r['stop_distance']:.2f} m "
                     f"| {r['min_distance']:.2f} m | {r['time_to_rest']:.2f} s "
                     f"| {r['min_time']:.2f} s | {r['a_max']:.2f} m/s² "
                     f"| {r['peak_deceleration']:.2f} m/s² | {r['farthest']:.2f} m "
                     f"| {r['flown_back']:.2f} m |")
    return "\n".join(lines)
