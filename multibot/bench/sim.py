"""``multibot bench sim``: the simulator's real-time factor with every sensor on.

Method. A scripted mission through the seam, as the robot layer drives it: a 20 Hz loop that
reads every sensor message (UAV odometry, IMU, status and downward camera; UGV odometry, status,
LiDAR scan and front camera), sends commands and sleeps 0.05 s on the simulator's clock. The UAV
takes off to 5 m and flies a lawnmower over the arena at up to 4 m/s; the UGV wanders, turning
away from what its LiDAR sees ahead. Measured three ways:

* ``all_sensors``: every scan and frame produced at its default rate whether or not it is read
  (eager; physics 240 Hz, estimate 60 Hz, downward camera 640x480 at 30 Hz, front camera
  320x240 at 10 Hz, LiDAR 360 beams at 10 Hz) -- the headline ``real_time_factor``;
* ``on_demand``: sensors produced when the loop asks (at most at their rates), as a real run;
* ``no_cameras``: physics, estimate, odometry and LiDAR only.

Wall time by ``time.perf_counter`` around the whole loop (the robot-side calls included), one
thread, OpenCV limited to one thread; CPU time by ``time.process_time``. The machine may be
shared: the CPU-time factor is the steadier figure.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable
from typing import Any

import cv2
import numpy as np

from multibot.sim.drivers import sim_team
from multibot.sim.simulator import SimConfig, Simulator
from multibot.sim.worldgen import generate_world

LOOP_DT = 0.05  # [s] robot-layer loop period
FLEET = {"uav": 2, "ugv": 2}  # the fleet measured: four robots
SEARCH_FRAME_PERIOD = 0.4  # [s] how often a search reads the camera (SearchConfig)


def _lawnmower(half: float, altitude: float) -> list[tuple[float, float, float]]:
    pts = []
    for i, y in enumerate(np.arange(-half + 2.0, half - 1.0, 3.0)):
        xs = (-half + 2.0, half - 2.0) if i % 2 == 0 else (half - 2.0, -half + 2.0)
        pts += [(xs[0], float(y), altitude), (xs[1], float(y), altitude)]
    return pts


def run_mission(sim: Simulator, seconds: float, *, cameras: bool = True,
                on_loop: Callable[[], None] | None = None, camera_period: float = 0.0,
                front: bool = True) -> dict[str, int]:
    """Drive the scripted mission for ``seconds`` of simulated time on every robot of the
    world; returns message counts. ``on_loop`` is called once per loop (e.g. to record
    trails). ``camera_period`` [s]: read the downward cameras at most this often (as a search
    does, 0.4 s), else every loop; ``front``: read the UGVs' front cameras."""
    team = sim_team(sim)
    clock = team.clock
    uavs, ugvs = list(team.uavs().values()), list(team.ugvs().values())
    routes = []
    for k, uav in enumerate(uavs):  # each UAV on its own layer, lanes shifted
        uav.arm()
        uav.takeoff(5.0 + 1.5 * k)
        route = _lawnmower(sim.world.half, 5.0 + 1.5 * k)
        routes.append(route[k % len(route):] + route[:k % len(route)])
    legs = [0] * len(uavs)
    counts = {"loops": 0, "frames": 0, "scans": 0}
    last_frame = [-1.0] * len(uavs)
    last_scan = [-1.0] * len(ugvs)
    next_frame = 0.0
    while clock.now() < seconds:
        look = cameras and clock.now() >= next_frame
        if look:
            next_frame = clock.now() + camera_period
        for k, uav in enumerate(uavs):
            odo = uav.odometry()
            uav.imu()
            status = uav.status()
            if look:
                frame = uav.camera()
                if frame is not None and frame.stamp != last_frame[k]:
                    counts["frames"] += 1
                    last_frame[k] = frame.stamp
            if status.mode is not None and status.mode.value == "flying":
                route = routes[k]
                x, y, z = route[legs[k] % len(route)]
                if math.dist((odo.pose.x, odo.pose.y), (x, y)) < 0.5:
                    legs[k] += 1
                    x, y, z = route[legs[k] % len(route)]
                uav.set_position(x, y, z)
        for k, ugv in enumerate(ugvs):
            ugv.odometry()
            ugv.status()
            scan = ugv.scan()
            if cameras and front:
                ugv.camera()
            if scan is not None:
                if scan.stamp != last_scan[k]:
                    counts["scans"] += 1
                    last_scan[k] = scan.stamp
                angles = scan.angle_min + scan.angle_increment * np.arange(len(scan.ranges))
                ahead = scan.ranges[np.abs(np.angle(np.exp(1j * angles))) < 0.5]
                if float(np.min(ahead)) < 1.2:
                    ugv.cmd_vel(0.0, 1.2)
                else:
                    ugv.cmd_vel(1.0, 0.15 * math.sin(clock.now() / 3.0 + k))
        counts["loops"] += 1
        if on_loop is not None:
            on_loop()
        clock.sleep(LOOP_DT)
    return counts


def _measure(seed: int, seconds: float, *, eager: bool, cameras: bool,
             fleet: dict[str, int] | None = None, camera_period: float = 0.0,
             front: bool = True) -> dict[str, Any]:
    sim = Simulator(generate_world(seed, fleet=fleet), seed=seed,
                    config=SimConfig(eager_sensors=eager))
    wall0, cpu0 = time.perf_counter(), time.process_time()
    counts = run_mission(sim, seconds, cameras=cameras, camera_period=camera_period,
                         front=front)
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    per_sim_s = {k: round(1e3 * v[0] / sim.time, 3) for k, v in sim.timing.items()}
    per_call = {k: round(1e3 * v[0] / v[1], 4) for k, v in sim.timing.items() if v[1]}
    produced = {k: v[1] for k, v in sim.timing.items()}
    return {"real_time_factor": round(sim.time / wall, 2),
            "cpu_real_time_factor": round(sim.time / max(cpu, 1e-9), 2),
            "sim_seconds": round(sim.time, 3), "wall_seconds": round(wall, 3),
            "cpu_seconds": round(cpu, 3), "ms_per_sim_second": per_sim_s,
            "ms_per_call": per_call, "produced": produced,
            "robots": len(sim.quads) + len(sim.ugvs), "collisions": sim.collisions, **counts}


def _cpu_ms(fn: Callable[[], object], repeat: int) -> float:
    """CPU milliseconds per call (``time.process_time``; steadier on a shared machine)."""
    fn()
    t0 = time.process_time()
    for _ in range(repeat):
        fn()
    return round(1e3 * (time.process_time() - t0) / repeat, 4)


def _flight_poses(n: int, half: float) -> list[Any]:
    """``n`` downward-camera poses of a lawnmower at 5 m, slightly tilted, yaw turning."""
    from multibot.robots.interface import Pose

    span = half - 2.0
    return [Pose(-span + 2 * span * (i % 40) / 40, -span + 3.0 * (i // 40), 5.0,
                 0.03 * math.sin(i / 7), 0.05 * math.cos(i / 5), 0.05 * i) for i in range(n)]


def _ground_poses(n: int, half: float) -> list[Any]:
    """``n`` front-camera (UGV) poses inside the arena, facing every way."""
    from multibot.robots.interface import Pose

    span = half - 1.5
    return [Pose(span * math.sin(i / 3), span * math.cos(i / 4), 0.0, yaw=0.4 * i)
            for i in range(n)]


def render_stages(world: Any, poses: list[Any], info: Any, noise: float) -> dict[str, float]:
    """CPU ms per frame of each stage of the renderer (``multibot.sim.camera.render_grey``, the
    frames the simulator gives), noise included, over ``poses`` (one render each after a
    warm-up); ``colour``: turning such a frame into BGR, which is done only for a reader of
    ``CameraImage.image`` (not counted in ``total``)."""
    from multibot.sim.camera import render_grey

    rng = np.random.default_rng(0)
    render_grey(world, poses[0], info, noise=noise, rng=rng)
    totals: dict[str, float] = {}
    frames = []
    t0 = time.process_time()
    for pose in poses:
        frames.append(render_grey(world, pose, info, noise=noise, rng=rng, stages=totals))
    total = time.process_time() - t0
    out = {k: round(1e3 * v / len(poses), 4) for k, v in totals.items()}
    out["total"] = round(1e3 * total / len(poses), 4)
    t0 = time.process_time()
    for frame in frames:
        frame.colour()
    out["colour"] = round(1e3 * (time.process_time() - t0) / len(poses), 4)
    return out


def components(seed: int = 0) -> dict[str, float]:
    """CPU cost of each part in isolation [ms per call]."""
    from multibot.robots.interface import Pose
    from multibot.sim.camera import add_grey_noise, render_grey
    from multibot.sim.config import SimConfig as Config

    world = generate_world(seed)
    sim = Simulator(world, seed=seed)
    team = sim_team(sim)
    team.uav.arm()
    team.uav.takeoff(5.0)
    team.ugv.cmd_vel(0.5, 0.2)
    sim.step(240)
    team.uav.set_position(3.0, 2.0, 5.0)
    cfg = Config()
    rng = np.random.default_rng(0)
    pose = Pose(1.0, 1.0, 5.0, 0.03, -0.02, 0.7)
    ugv = world.start("ugv")
    front = Pose(ugv.x, ugv.y, 0.0, yaw=ugv.yaw)
    frame = render_grey(world, pose, cfg.camera_info).grey
    return {
        "world_generation": _cpu_ms(lambda: generate_world(seed + 1), 5),
        "physics_step": _cpu_ms(lambda: sim.step(1), 2000),
        "lidar_scan": _cpu_ms(lambda: sim.lidar.scan(ugv.x, ugv.y, ugv.yaw, rng), 200),
        "downward_render": _cpu_ms(lambda: render_grey(world, pose, cfg.camera_info), 60),
        "downward_noise": _cpu_ms(lambda: add_grey_noise(frame, cfg.camera_noise, rng), 60),
        "front_render": _cpu_ms(lambda: render_grey(world, front, cfg.front_info), 60),
    }


def stages(seed: int = 0) -> dict[str, dict[str, float]]:
    """Per-stage CPU ms per frame of both cameras, over 120 poses each along a flight / drive."""
    from multibot.sim.config import SimConfig as Config

    world, cfg = generate_world(seed), Config()
    return {"downward": render_stages(world, _flight_poses(120, world.half), cfg.camera_info,
                                      cfg.camera_noise),
            "front": render_stages(world, _ground_poses(120, world.half), cfg.front_info,
                                   cfg.camera_noise)}


def run_benchmark(seed: int = 0, seconds: float = 60.0) -> dict[str, Any]:
    """All three measurements; the top-level ``real_time_factor`` is ``all_sensors``'."""
    threads = cv2.getNumThreads()
    cv2.setNumThreads(1)
    try:
        # warm the caches (floor texture, noise bank) outside the timed runs
        _measure(seed, 1.0, eager=True, cameras=True)
        all_sensors = _measure(seed, seconds, eager=True, cameras=True)
        on_demand = _measure(seed, seconds, eager=False, cameras=True)
        no_cameras = _measure(seed, seconds, eager=False, cameras=False)
        # four robots with what missions read: UAV cameras every 0.4 s (a search's frames),
        # every LiDAR scan, no front camera
        fleet = _measure(seed, seconds, eager=False, cameras=True, fleet=FLEET,
                         camera_period=SEARCH_FRAME_PERIOD, front=False)
        parts = components(seed)
        per_stage = stages(seed)
    finally:
        cv2.setNumThreads(threads)
    cfg = SimConfig()
    return {
        "real_time_factor": all_sensors["real_time_factor"],
        "target": 50.0,
        "seed": seed,
        "rates_hz": {"physics": round(1 / cfg.dt), "estimate": cfg.estimator_rate,
                     "downward_camera": cfg.camera_rate, "front_camera": cfg.front_camera_rate,
                     "lidar": cfg.lidar.rate, "robot_loop": 1 / LOOP_DT},
        "camera_px": {"downward": [cfg.camera_info.width, cfg.camera_info.height],
                      "front": [cfg.front_info.width, cfg.front_info.height]},
        "all_sensors": all_sensors,
        "on_demand": on_demand,
        "no_cameras": no_cameras,
        "fleet_mission_sensors": fleet,
        "fleet_target": 20.0,
        "components_cpu_ms": parts,
        "render_stages_cpu_ms": per_stage,
        "load_average": _load(),
    }


def _load() -> list[float] | None:
    """The machine's 1, 5, 15 min load averages (a shared machine slows every figure)."""
    try:
        return [round(v, 2) for v in os.getloadavg()]
    except OSError:
        return None


def format_table(result: dict[str, Any]) -> str:
    """The human-readable table of ``run_benchmark``'s result."""
    rows = [("mode", "RTF wall", "RTF cpu", "physics", "lidar", "camera", "front",
             "ms / sim s")]
    for mode in ("all_sensors", "on_demand", "no_cameras", "fleet_mission_sensors"):
        r = result[mode]
        ms = r["ms_per_sim_second"]
        rows.append((mode, f"{r['real_time_factor']:.1f}x", f"{r['cpu_real_time_factor']:.1f}x",
                     f"{ms['physics']:.1f}", f"{ms['lidar']:.1f}", f"{ms['camera']:.1f}",
                     f"{ms['front']:.1f}", f"{1e3 * r['wall_seconds'] / r['sim_seconds']:.1f}"))
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.rjust(w) for c, w in zip(row, widths, strict=True)) for row in rows]
    a = result["all_sensors"]
    per = ", ".join(f"{k} {v:.3f} ms" for k, v in a["ms_per_call"].items())
    parts = ", ".join(f"{k} {v:.3f}" for k, v in result["components_cpu_ms"].items())
    lines += ["", f"per call (physics per step): {per}",
              f"CPU ms per call in isolation: {parts}"]
    for camera, st in result["render_stages_cpu_ms"].items():
        lines.append(f"{camera} frame, CPU ms per stage (120 poses): " +
                     ", ".join(f"{k} {v:.3f}" for k, v in st.items()))
    lines += [f"load average during the run: {result['load_average']}",
              f"simulated {a['sim_seconds']:.0f} s per mode, seed {result['seed']}; "
              f"real_time_factor (all sensors at default rates) = {result['real_time_factor']}x "
              f"(target {result['target']:.0f}x); four robots with the sensors missions read "
              f"(fleet_mission_sensors) = {result['fleet_mission_sensors']['real_time_factor']}x "
              f"(target {result['fleet_target']:.0f}x)"]
    return "\n".join(lines)
