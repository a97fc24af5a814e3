"""``multibot bench ros``: latencies and CPU of the robots over ROS 2 and MAVLink.

Against a fresh ``multibot sim --serve ros2,mavlink --rtf R`` (R = 1 by default: wall and sim
time agree), through the ``ros2`` backend:

- command-to-motion: from ``cmd_vel`` (UGV, at rest) or a velocity setpoint (UAV, hovering) to the
  first odometry / LOCAL_POSITION_NED that shows the robot moving (UGV > 0.02 m/s; UAV > 0.1 m/s
  along the command, 5 sigma of its velocity estimate's noise), wall time: transport, the
  vehicle's own response and the report rate together;
- stop: from ``stop()`` (UGV at 0.5 m/s) or ``hold()`` (UAV at 2 m/s) to the first report that
  the speed is falling (by 0.02 / 0.1 m/s: the command reached the robot and it acted on it);
- CPU of the simulator process serving nothing, ROS 2 only, MAVLink only and both (idle robots,
  a subscriber on nothing), and of this process (drivers + executor) while idle: seconds of CPU
  per second of wall time, from /proc.
Median and maximum over ``trials``.
"""

from __future__ import annotations

import statistics
import sys
import time
from typing import Any

from multibot.ros.bench import _cpu_seconds, _Server


def _first(predicate: Any, timeout: float) -> float | None:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if predicate():
            return time.monotonic() - t0
        time.sleep(0.0005)
    return None


def _stats(values: list[float]) -> dict[str, float]:
    ms = [v * 1000 for v in values]
    return {"median_ms": round(statistics.median(ms), 1), "max_ms": round(max(ms), 1),
            "n": len(ms)}


def _ugv_trials(backend: Any, trials: int) -> tuple[list[float], list[float]]:
    ugv, go, stop = backend.ugv, [], []
    for i in range(trials):
        sign = 1.0 if i % 2 == 0 else -1.0
        backend.clock.sleep(0.5)
        t = ugv.odometry().twist.vx
        if abs(t) > 0.02:
            continue
        ugv.cmd_vel(0.5 * sign, 0.0)
        dt = _first(lambda s=sign: s * ugv.odometry().twist.vx > 0.02, 2.0)
        if dt is not None:
            go.append(dt)
        _first(lambda s=sign: s * ugv.odometry().twist.vx > 0.45, 3.0)
        v = abs(ugv.odometry().twist.vx)
        ugv.stop()
        dt = _first(lambda v=v: abs(ugv.odometry().twist.vx) < v - 0.02, 2.0)
        if dt is not None:
            stop.append(dt)
        _first(lambda: abs(ugv.odometry().twist.vx) < 0.01, 3.0)
    return go, stop


def _uav_trials(backend: Any, trials: int) -> tuple[list[float], list[float]]:
    uav, clock, go, stop = backend.uav, backend.clock, [], []
    uav.arm()
    uav.takeoff(3.0)
    clock.sleep(4.0)

    def speed() -> float:
        t = uav.odometry().twist
        return (t.vx * t.vx + t.vy * t.vy) ** 0.5

    def along(sign: float) -> float:  # the estimate's velocity noise is 0.02 m/s (1 sigma)
        return sign * uav.odometry().twist.vx

    for i in range(trials):
        sign = 1.0 if i % 2 == 0 else -1.0
        uav.hold()  # Hold brakes back to where it was told: wait until it is still again
        _first(lambda: speed() < 0.05, 5.0)
        clock.sleep(2.0)
        _first(lambda: speed() < 0.05, 5.0)
        uav.set_velocity(2.0 * sign, 0.0, 0.0)
        dt = _first(lambda s=sign: along(s) > 0.1, 2.0)
        if dt is not None:
            go.append(dt)
        end = clock.now() + 1.5
        while clock.now() < end:
            uav.set_velocity(2.0 * sign, 0.0, 0.0)
            clock.sleep(0.05)
        v = along(sign)
        uav.hold()
        dt = _first(lambda s=sign, v=v: along(s) < v - 0.1, 2.0)
        if dt is not None:
            stop.append(dt)
    uav.land()
    clock.sleep(6.0)
    return go, stop


def _ack_round_trips(backend: Any, trials: int) -> list[float]:
    """COMMAND_LONG -> COMMAND_ACK: MAVLink transport and the vehicle's handling alone."""
    from multibot.ros import px4
    from multibot.ros.px4 import mavlink

    out = []
    for _ in range(trials):
        t0 = time.monotonic()
        backend.uav._command(mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
                             px4.MAIN_AUTO, px4.AUTO_LOITER)
        out.append(time.monotonic() - t0)
        time.sleep(0.05)
    return out


def _idle_cpu(serve: str | None, seconds: float) -> float:
    """CPU per wall second of a served simulator with nobody connected (None: the simulator
    stepping alone, in a thread of this process)."""
    if serve is None:
        from multibot.sim.simulator import Simulator

        sim = Simulator.from_seed(0)
        c0 = time.process_time()
        sim.start(1.0)
        time.sleep(seconds)
        sim.close()
        return (time.process_time() - c0) / seconds
    server = _Server(0, 1.0, None, serve=serve)
    try:
        time.sleep(1.0)
        c0 = _cpu_seconds(server.proc.pid)
        time.sleep(seconds)
        return (_cpu_seconds(server.proc.pid) - c0) / seconds
    finally:
        server.stop()


def run_latency(*, rtf: float = 1.0, trials: int = 10, cpu_seconds: float = 10.0,
                progress: Any = sys.stderr) -> dict[str, Any]:
    from multibot.ros.backend import Ros2Backend

    out: dict[str, Any] = {"rtf": rtf, "trials": trials}
    server = _Server(0, rtf, None)
    try:
        backend = Ros2Backend()
        try:
            backend.connect()
            c0, w0 = time.process_time(), time.monotonic()
            time.sleep(cpu_seconds / 2)
            out["cpu_drivers_idle_per_s"] = round((time.process_time() - c0) /
                                                  (time.monotonic() - w0), 3)
            progress.write("UGV trials...\n")
            go, stop = _ugv_trials(backend, trials)
            out["ugv_cmd_vel_to_motion"], out["ugv_stop"] = _stats(go), _stats(stop)
            progress.write("UAV trials...\n")
            go, stop = _uav_trials(backend, trials)
            out["uav_setpoint_to_motion"], out["uav_hold"] = _stats(go), _stats(stop)
            out["uav_command_ack"] = _stats(_ack_round_trips(backend, trials))
        finally:
            backend.close()
    finally:
        server.stop()
    progress.write("CPU of the simulator process...\n")
    out["cpu_sim_per_s"] = {name or "none (simulator thread only)": round(
        _idle_cpu(name, cpu_seconds), 3) for name in (None, "ros2", "mavlink", "ros2,mavlink")}
    return out


def format_latency(r: dict[str, Any]) -> str:
    lines = [f"bench ros: rtf {r['rtf']:g}, {r['trials']} trials (wall time, median / max)"]
    for key, label in (("ugv_cmd_vel_to_motion", "UGV cmd_vel -> moving (ROS 2)"),
                       ("ugv_stop", "UGV stop -> slowing (ROS 2)"),
                       ("uav_setpoint_to_motion", "UAV velocity setpoint -> moving (MAVLink)"),
                       ("uav_hold", "UAV hold -> slowing (MAVLink)"),
                       ("uav_command_ack", "UAV COMMAND_LONG -> COMMAND_ACK (MAVLink)")):
        s = r[key]
        lines.append(f"  {label:45s} {s['median_ms']:7.1f} / {s['max_ms']:7.1f} ms  (n={s['n']})")
    lines.append("  CPU [s per s] of the simulator process, robots idle:")
    for name, v in r["cpu_sim_per_s"].items():
        lines.append(f"    serving {name:33s} {v:.3f}")
    lines.append("  CPU [s per s] of the robot-side drivers, idle: "
                 f"{r['cpu_drivers_idle_per_s']:.3f}")
    return "\n".join(lines)
