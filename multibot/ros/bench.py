"""``multibot bench missions --robots ros2``: the scenarios of multibot/bench/missions.py with
each robot in another process, over ROS 2 and MAVLink.

For each scenario and seed a fresh ``multibot sim --seed S --serve ros2,mavlink --rtf R --json``
(with ``--fleet uav=K,ugv=M``: the fleet's scenarios, on a simulator serving that fleet) is
started; the robot layer drives it through the ``ros2`` backend; the simulator's summary on
exit (ground truth, collisions) scores the run, as the in-process bench does from its simulator.
Times are simulated seconds (the robots' clock); wall seconds include nothing of the start-up.
CPU per process is measured from /proc: the simulator process (world + both bridges) and this
process (the robot layer + drivers), per second of wall time while the mission ran.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterable
from typing import Any, TextIO

import numpy as np

from multibot.bench.missions import (
    FLEET_SCENARIOS,
    FLEET_STREAM,
    SCENARIOS,
    _aggregate,
    map_quality,
    time_ratios,
)
from multibot.domain.competency import default_library
from multibot.domain.landmarks import LandmarkLibrary
from multibot.robots.interface import Pose


def _cpu_seconds(pid: int) -> float:
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


class _Server:
    """One simulator process; ``stop()`` returns its summary."""

    def __init__(self, seed: int, rtf: float, camera_rate: float | None,
                 serve: str = "ros2,mavlink", fleet: dict[str, int] | None = None) -> None:
        args = [sys.executable, "-m", "multibot.cli", "sim", "--seed", str(seed), "--serve",
                serve, "--rtf", str(rtf), "--json"]
        if fleet is not None:
            args += ["--fleet", ",".join(f"{k}={v}" for k, v in fleet.items())]
        if camera_rate is not None:
            args += ["--camera-rate", str(camera_rate)]
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     text=True)
        ready = threading.Event()

        def read() -> None:
            assert self.proc.stderr is not None
            for line in self.proc.stderr:
                if "serving" in line:
                    ready.set()

        threading.Thread(target=read, daemon=True).start()
        if not ready.wait(60.0):
            self.proc.kill()
            raise RuntimeError("the simulator did not start")

    def stop(self) -> dict[str, Any]:
        self.proc.send_signal(signal.SIGTERM)
        out, _ = self.proc.communicate(timeout=30)
        lines = [ln for ln in out.splitlines() if ln.startswith("{")]
        return json.loads(lines[-1]) if lines else {}


def run_one(plan: Any, seed: int, setup: Any, *, rtf: float,
            camera_rate: float | None, fleet: dict[str, int] | None = None) -> dict[str, Any]:
    from multibot.core.dispatch import Dispatcher
    from multibot.robots.layer import LayerConfig
    from multibot.ros.backend import Ros2Backend
    from multibot.sim.worldgen import generate_world

    world = generate_world(seed, fleet=fleet)
    server = _Server(seed, rtf, camera_rate, fleet=fleet)
    backend = None
    try:
        backend = Ros2Backend(names=[r.name for r in world.robots])
        backend.connect()
        landmarks = LandmarkLibrary()
        dispatcher = Dispatcher(backend.team, default_library().for_fleet(backend.team.robots),
                                landmarks,
                                config=LayerConfig(sync_detection=False))
        if setup is not None:
            setup(None, dispatcher)
        cpu_sim, cpu_self = _cpu_seconds(server.proc.pid), time.process_time()
        wall, t0 = time.perf_counter(), backend.clock.now()
        results = dispatcher.execute(plan)
        wall = time.perf_counter() - wall
        sim_seconds = backend.clock.now() - t0
        cpu_sim = _cpu_seconds(server.proc.pid) - cpu_sim
        cpu_self = time.process_time() - cpu_self
        dispatcher.close()
    finally:
        if backend is not None:
            backend.close()
        summary = server.stop()
    final = summary.get("final", {})
    truth = {k: Pose(v["x"], v["y"], v["z"], 0.0, 0.0, v["yaw"]) for k, v in final.items()}
    row: dict[str, Any] = {
        "success": len(results) == len(plan.tasks) and all(r.success for r in results),
        "reason": next((r.reason for r in results if not r.success), ""),
        "sim_seconds": sim_seconds, "wall_seconds": wall,
        "collisions": int(summary.get("collisions", 0)), "cpu_seconds": cpu_self,
        "cpu_sim_per_s": cpu_sim / wall, "cpu_layer_per_s": cpu_self / wall}
    if any(t.robot == "ugv" for t in plan.tasks) and summary:
        row.update(map_quality(world, truth, dispatcher))
    errors = []
    for t in plan.tasks:
        if t.task == "searchNum":
            mark = landmarks.get(int(t.params["number"]))
            if mark is not None:
                true = world.landmark(int(t.params["number"]))
                errors.append(float(np.hypot(mark.x - true.x, mark.y - true.y)))
    if errors:
        row["landmark_error"] = max(errors)
    return row


def run_benchmark(seeds: Iterable[int], *, only: str | None = None, rtf: float = 4.0,
                  camera_rate: float | None = 10.0, progress: TextIO | None = None,
                  fleet: dict[str, int] | None = None) -> dict[str, Any]:
    """Every scenario (with ``fleet``: the fleet's scenarios) on every seed, as the in-process
    benchmark, each run against its own served simulator."""
    from multibot.sim.worldgen import generate_world

    names = None if not only else {n.strip() for n in only.split(",")}
    seeds = list(seeds)
    report: dict[str, Any] = {"seeds": len(seeds), "robots": "ros2", "rtf": rtf,
                              "scenarios": {}}
    if fleet is not None:
        report["fleet"] = dict(fleet)
    for k, sc in enumerate(FLEET_SCENARIOS if fleet is not None else SCENARIOS):
        if names is not None and sc.name not in names:
            continue
        rows = []
        for seed in seeds:
            stream = FLEET_STREAM if fleet is not None else k
            plan, oracle, setup = sc.build(generate_world(seed, fleet=fleet),
                                           np.random.default_rng([seed, stream]))
            row = run_one(plan, seed, setup, rtf=rtf, camera_rate=camera_rate, fleet=fleet)
            row.update(seed=seed, oracle_seconds=oracle)
            rows.append(row)
            if progress is not None:
                flag = 'ok  ' if row['success'] else 'FAIL'
                progress.write(f"{sc.name:40s} seed {seed:4d} {flag}"
                               f" {row['sim_seconds']:6.1f} s wall {row['wall_seconds']:5.2f} s "
                               f"cpu sim {row['cpu_sim_per_s']:.2f}/s layer "
                               f"{row['cpu_layer_per_s']:.2f}/s {row['reason']}\n")
                progress.flush()
        agg = _aggregate(rows)
        agg["cpu_sim_per_s_mean"] = round(float(np.mean([r["cpu_sim_per_s"] for r in rows])), 3)
        agg["cpu_layer_per_s_mean"] = round(float(np.mean([r["cpu_layer_per_s"] for r in rows])),
                                            3)
        report["scenarios"][sc.name] = agg
    ratios = time_ratios(report["scenarios"])
    if ratios:
        report["time_ratios"] = ratios
    return report
