"""``multibot sim`` (the world a seed makes, drawn or printed) and ``multibot bench sim``."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from multibot.commands.args import real, seed, speed_factor
from multibot.commands.world_args import add_arena_args, world_from_args
from multibot.domain.errors import ConfigError


def _sim(args: argparse.Namespace) -> int:
    try:
        world = world_from_args(args)
    except (ConfigError, ValueError) as exc:
        print(f"multibot sim: error: {exc}", file=sys.stderr)
        return 2
    if args.serve:
        return _serve(args, world)
    poses = None
    trails: dict[str, list[tuple[float, float]]] | None = None
    final = None
    if args.run:
        from multibot.bench.sim import run_mission
        from multibot.sim.drivers import sim_team
        from multibot.sim.simulator import Simulator

        sim = Simulator(world, seed=args.seed, realtime_factor=args.realtime)
        team = sim_team(sim)
        trails = {name: [] for name in team.robots}

        def record() -> None:
            for name, pose in sim.truth().items():
                trails[name].append((pose.x, pose.y))

        run_mission(sim, args.run, cameras=False, on_loop=record)
        poses = sim.truth()
        final = {name: {"x": p.x, "y": p.y, "z": p.z, "yaw": p.yaw} for name, p in poses.items()}
        final["collisions"] = sum(  # type: ignore[assignment]
            r.status().collisions for r in team.robots.values())
    if args.render:
        from multibot.sim.render import render_map, write_png

        title = f"seed {args.seed}" if not args.world else str(args.world)
        try:
            scale = args.scale if args.scale is not None else min(40.0, 4000.0 / world.size)
            write_png(args.render, render_map(world, px_per_m=scale, poses=poses,
                                              trails=trails, title=title))
        except OSError as exc:
            print(f"multibot sim: error: {exc}", file=sys.stderr)
            return 1
    if args.camera:
        from multibot.robots.interface import Pose
        from multibot.sim.camera import render_downward
        from multibot.sim.render import write_png

        try:
            values = [float(v) for v in args.pose.split(",")]
            if len(values) not in (3, 4) or not all(math.isfinite(v) for v in values) or \
                    not 0.1 <= values[2] <= 100.0:
                raise ValueError
        except ValueError:
            print("multibot sim: error: --pose takes X,Y,Z or X,Y,Z,YAW (m, m, m, rad; finite, "
                  "0.1 <= Z <= 100)", file=sys.stderr)
            return 2
        pose = Pose(values[0], values[1], values[2], yaw=values[3] if len(values) == 4 else 0.0)
        try:
            write_png(args.camera, render_downward(world, pose))
        except OSError as exc:
            print(f"multibot sim: error: {exc}", file=sys.stderr)
            return 1
    if args.json:
        out = world.to_dict()
        if final is not None:
            out["final"] = final
        print(json.dumps(out, sort_keys=True))
    elif args.yaml:
        print(world.to_yaml(), end="")
    else:
        print(f"arena {world.size:g} m x {world.size:g} m, {len(world.obstacles)} boxes, "
              f"{len(world.landmarks)} stickers")
        for r in world.robots:
            print(f"  {r.name} starts at ({r.x:.2f}, {r.y:.2f}), yaw {r.yaw:.2f} rad")
        for m in world.landmarks:
            print(f"  sticker {m.number} at ({m.x:.2f}, {m.y:.2f}), yaw {m.yaw:.2f} rad")
        if final is not None:
            print(f"after {args.run:g} s: " + ", ".join(
                f"{k} ({v['x']:.2f}, {v['y']:.2f}, {v['z']:.2f})"
                for k, v in final.items() if isinstance(v, dict)))
        for what, path in (("drawn", args.render), ("camera view", args.camera)):
            if path:
                print(f"{what} written to {path}")
    return 0


def _serve(args: argparse.Namespace, world: Any) -> int:
    try:
        from multibot.domain.fleet import robot_type
        from multibot.ros.serve import parse_protocols, serve

        protocols = parse_protocols(args.serve)
        uavs = [r.name for r in world.robots if robot_type(r.name) == "uav"]
        if len(uavs) > 10:  # PX4 SITL's offboard ports 14540-14549
            raise ValueError(f"--serve serves at most 10 UAVs, not {len(uavs)}")
        if not args.rtf > 0 or (args.camera_rate is not None and not args.camera_rate > 0):
            raise ValueError("--rtf and --camera-rate must be positive")
    except ImportError as exc:
        print(f"multibot sim: error: --serve needs the [ros] extra ({exc.name} is missing)",
              file=sys.stderr)
        return 2
    except ValueError as exc:
        print(f"multibot sim: error: {exc}", file=sys.stderr)
        return 2
    return serve(world, seed=args.seed, protocols=protocols, rtf=args.rtf,
                 camera_rate=args.camera_rate, summary=args.json)


def _bench(args: argparse.Namespace) -> int:
    from multibot.bench.sim import format_table, run_benchmark

    if not args.seconds > 0:
        print("multibot bench sim: error: --seconds must be positive", file=sys.stderr)
        return 2
    result = run_benchmark(seed=args.seed, seconds=args.seconds)
    print(json.dumps(result) if args.json else format_table(result))
    return 0


def _bench_ros(args: argparse.Namespace) -> int:
    try:
        from multibot.ros.latency import format_latency, run_latency
    except ImportError as exc:
        print(f"multibot bench ros: error: needs the [ros] extra ({exc.name} is missing)",
              file=sys.stderr)
        return 2
    if not args.rtf > 0 or args.trials < 1:
        print("multibot bench ros: error: --rtf must be positive and --trials at least 1",
              file=sys.stderr)
        return 2
    result = run_latency(rtf=args.rtf, trials=args.trials)
    print(json.dumps(result) if args.json else format_latency(result))
    return 0


def register(commands: argparse._SubParsersAction, bench: argparse._SubParsersAction,
             train: argparse._SubParsersAction) -> None:
    p = commands.add_parser("sim", help="the simulated world a seed makes (print, draw, run)")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--seed", type=seed, default=0, help="world seed (default 0)")
    src.add_argument("--world", metavar="FILE.yaml", help="load the world from YAML instead")
    add_arena_args(p)
    p.add_argument("--json", action="store_true", help="print the world as JSON")
    p.add_argument("--yaml", action="store_true", help="print the world as YAML")
    p.add_argument("--render", metavar="FILE.png", help="draw the world from above")
    p.add_argument("--scale", type=real(1.0, 400.0, what="pixels per metre"), default=None,
                   help="pixels per metre of --render (default 40, at most 4000 px a side)")
    p.add_argument("--camera", metavar="FILE.png",
                   help="write what the UAV's downward camera sees from --pose")
    p.add_argument("--pose", default="0,0,5,1.5708", metavar="X,Y,Z[,YAW]",
                   help="UAV pose for --camera (default 0,0,5,1.5708: 5 m up, facing north)")
    p.add_argument("--run", type=real(0.0, 3600.0, what="seconds"), default=0.0, metavar="SECONDS",
                   help="fly and drive the demo mission for SECONDS (trails in --render)")
    p.add_argument("--realtime", type=speed_factor, default=None, metavar="FACTOR",
                   help="with --run: pace at FACTOR x real time (default: as fast as it can)")
    p.add_argument("--serve", default=None, metavar="ros2,mavlink",
                   help="run the world as its own process and serve its robots over these "
                        "protocols until interrupted (--json: a summary on exit)")
    p.add_argument("--rtf", type=float, default=1.0, metavar="R",
                   help="with --serve: R x real time (default 1)")
    p.add_argument("--camera-rate", type=float, default=None, metavar="HZ",
                   help="with --serve: camera frame rate [Hz of sim time] (default: the sim's)")
    p.set_defaults(func=_sim)
    b = bench.add_parser("sim", help="simulator real-time factor with every sensor on")
    b.add_argument("--json", action="store_true")
    b.add_argument("--seed", type=seed, default=0)
    b.add_argument("--seconds", type=real(0.0, 3600.0, lo_open=True, what="seconds"),
                   default=60.0, help="simulated seconds per mode")
    b.set_defaults(func=_bench)
    r = bench.add_parser("ros", help="latency and CPU of the robots over ROS 2 and MAVLink")
    r.add_argument("--json", action="store_true")
    r.add_argument("--rtf", type=float, default=1.0, help="the served simulator's pace")
    r.add_argument("--trials", type=int, default=10)
    r.set_defaults(func=_bench_ros)
