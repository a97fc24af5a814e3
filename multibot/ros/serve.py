"""``multibot sim --serve ros2,mavlink``: the world as its own process, serving its robots over
the real protocols until interrupted (SIGINT / SIGTERM), at ``rtf`` x real time.

Every robot of the world is served under its own name: ``/ugv/*`` for a single UGV, ``/ugv1/*``,
``/ugv2/*`` in a fleet; a UAV per PX4 SITL instance (system id i + 1, offboard port 14540 + i,
GCS 14550; sim_px4.py), its camera under ``/uavN/camera/*``.

Faults on purpose (tests, demonstrations): SIGUSR1 takes the MAVLink vehicles' links down or back
up (a killed and restarted PX4 bridge); SIGUSR2 does the same for the UGVs' ROS 2 topics. On exit
it prints one JSON line to stdout when asked (``--json``): simulated seconds, the final ground
truth, the UGVs' collisions, the world's events and the vehicles' mode logs (``vehicle_log``: the
first UAV's, ``vehicle_logs``: each by name; for benchmarks and tests, never the robot layer).
"""

from __future__ import annotations

import json
import signal
import sys
import threading
from typing import Any

from multibot.ros import local_discovery_defaults
from multibot.sim.simulator import Simulator
from multibot.sim.world import WorldSpec

PROTOCOLS = ("ros2", "mavlink")


def parse_protocols(text: str) -> tuple[str, ...]:
    names = tuple(p.strip() for p in text.split(",") if p.strip())
    bad = [p for p in names if p not in PROTOCOLS]
    if bad or not names:
        raise ValueError(f"--serve takes a comma-separated list of {', '.join(PROTOCOLS)}"
                         f"{f' (not {bad[0]!r})' if bad else ''}")
    return names


def serve(world: WorldSpec, *, seed: int, protocols: tuple[str, ...], rtf: float,
          camera_rate: float | None = None, summary: bool = False) -> int:
    """Run until SIGINT/SIGTERM; 0 on a clean stop."""
    if not rtf > 0:
        raise ValueError("--rtf must be positive")
    local_discovery_defaults()
    sim = Simulator(world, seed=seed)
    stop = threading.Event()
    ros: Any = None
    vehicles: list[Any] = []
    context: Any = None
    node: Any = None
    executor: Any = None
    spin: Any = None
    if "ros2" in protocols:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions

        from multibot.ros.sim_ros import SimRosBridge

        context = rclpy.Context()
        rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
        node = rclpy.create_node("multibot_sim", context=context)
        ros = SimRosBridge(sim, node, camera_rate=camera_rate)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        spin = threading.Thread(target=executor.spin, name="sim-ros-spin", daemon=True)
    if "mavlink" in protocols:
        from multibot.ros.sim_px4 import Px4Vehicle, instance_ports

        vehicles = [Px4Vehicle(sim, robot=name, system_id=i + 1, ports=instance_ports(i))
                    for i, name in enumerate(sim.quads)]

    def on_stop(signum: int, frame: Any) -> None:
        stop.set()

    def toggle_vehicle(signum: int, frame: Any) -> None:
        for vehicle in vehicles:
            threading.Thread(target=vehicle.close if vehicle.running else vehicle.start).start()

    def toggle_ugv(signum: int, frame: Any) -> None:
        if ros is not None:
            (ros.ugv_up.clear if ros.ugv_up.is_set() else ros.ugv_up.set)()

    signal.signal(signal.SIGINT, on_stop)
    signal.signal(signal.SIGTERM, on_stop)
    signal.signal(signal.SIGUSR1, toggle_vehicle)
    signal.signal(signal.SIGUSR2, toggle_ugv)
    sim.start(rtf)
    if ros is not None:
        spin.start()
        ros.start()
    for vehicle in vehicles:
        vehicle.start()
    served = []
    if ros is not None:
        served.append("ros2 (/clock, " + ", ".join(
            [f"/{n}/*" for n in sim.ugvs] + [f"/{n}/camera/*" for n in sim.quads]) + ")")
    for vehicle in vehicles:
        served.append(f"mavlink {vehicle.robot} (system {vehicle.system_id}, udp 127.0.0.1:"
                      f"{', :'.join(str(p) for p in vehicle.ports)})")
    print(f"multibot sim: serving {', '.join(served)} at {rtf:g}x real time; Ctrl-C stops",
          file=sys.stderr, flush=True)
    try:
        while not stop.wait(0.2):
            pass
    finally:
        for vehicle in vehicles:
            vehicle.close()
        if ros is not None:
            ros.close()
            executor.shutdown(timeout_sec=1.0)
            node.destroy_node()
            rclpy.shutdown(context=context)
        sim.close()
    if summary:
        truth = sim.truth()
        logs = {v.robot: [[round(t, 3), text] for t, text in v.log] for v in vehicles}
        print(json.dumps({
            "sim_seconds": round(sim.time, 3),
            "final": {k: {"x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3),
                          "yaw": round(p.yaw, 4)} for k, p in truth.items()},
            "collisions": sum(u.collisions for u in sim.ugvs.values()),
            "events": sim.events_since(0),
            "vehicle_log": logs[next(iter(logs))] if logs else [],
            "vehicle_logs": logs,
            "cmd_vel_received": 0 if ros is None else ros.commands}), flush=True)
    return 0
