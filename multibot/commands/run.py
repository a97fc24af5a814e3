"""``multibot run`` and ``multibot bench missions`` (shared/CONTRACT.md).

    multibot run "COMMAND" --seed N --json     plan (language path), execute on the robots
                                              (``--robots NAME``, default the simulator),
                                              print one JSON object
    multibot run --plan-json '{"tasks":[...]}'  execute given task codes, no language model
    multibot bench missions [--seeds N]        the six tasks and 2-/3-step missions over seeds
                            [--arena SIZE]    ... on generated worlds of that size

Headless and faster than real time unless ``--realtime FACTOR``. Without ``--json`` a readable
log with the operator messages of the paper's Table 1.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING, Any

from multibot.commands import check_robots, robots_arg
from multibot.commands.world_args import add_arena_args, generated_options, world_from_args
from multibot.domain.errors import ConfigError
from multibot.domain.tasks import Plan, Task

if TYPE_CHECKING:
    from multibot.robots.events import MissionEvent


def _plan_from_json(text: str) -> Plan:
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        return Plan(error=f"--plan-json is not JSON: {exc}")
    if isinstance(data, list):
        data = {"tasks": data}
    if not isinstance(data, dict) or not isinstance(data.get("tasks"), list):
        return Plan(error='--plan-json must be {"tasks": [...]}')
    try:
        tasks = tuple(Task.from_dict(t) for t in data["tasks"])
    except (KeyError, TypeError, AttributeError) as exc:
        return Plan(error=f"--plan-json has a malformed task: {exc}")
    if data.get("error"):
        return Plan(error=str(data["error"]))
    return Plan(tasks)


def _plan(args: argparse.Namespace, world: Any) -> Plan:
    if args.plan_json is not None:
        return _plan_from_json(args.plan_json)
    if not args.text:
        return Plan(error="no command given (a COMMAND or --plan-json)")
    from multibot.core.planner import make_planner
    from multibot.domain.competency import default_library
    from multibot.domain.errors import MultibotError

    try:  # coordinates are checked against the world's arena, robot names its fleet
        library = default_library().for_site(world.site).for_fleet(r.name for r in world.robots)
        planner = make_planner(args.backend, library)
    except MultibotError as exc:
        return Plan(error=f"language backend failed: {exc}")
    try:
        return planner.plan(args.text)
    finally:
        planner.close()


def _log_event(event: MissionEvent) -> None:
    from multibot.robots.events import TaskFinished, TaskStarted

    if not event.message:
        return
    if isinstance(event, TaskStarted):
        print(f"  > {event.message}", flush=True)
    elif isinstance(event, TaskFinished):
        print(f"  < {event.message}", flush=True)
    else:
        print(f"MultiBotGPT: {event.message}", flush=True)


def cmd_run(args: argparse.Namespace) -> int:
    from multibot.app.mission import run_plan

    check_robots(args.robots)  # an unknown name: one line, before any planning
    try:
        world = world_from_args(args)
    except ConfigError as exc:
        print(f"multibot run: {exc}", file=sys.stderr)
        return 2
    plan = _plan(args, world)
    if not args.json:
        print(f"Mission: {args.text or args.plan_json}")
    outcome = run_plan(plan, world, seed=args.seed, robots=args.robots,
                       on_event=None if args.json else _log_event, realtime_factor=args.realtime)
    if args.json:
        print(json.dumps(outcome.to_dict()))
    else:
        for name, p in outcome.final.items():
            print(f"  {name}: x={p['x']:.2f} y={p['y']:.2f} z={p['z']:.2f} yaw={p['yaw']:.2f}")
        print(f"  {'success' if outcome.success else 'failure'} in {outcome.sim_seconds:.1f} s "
              f"of simulated time ({outcome.wall_seconds:.2f} s wall)")
    return 0 if outcome.success else 1


def cmd_bench_missions(args: argparse.Namespace) -> int:
    from multibot.bench.missions import format_report, run_benchmark

    check_robots(args.robots)
    try:
        options = generated_options(args)
    except ConfigError as exc:
        print(f"multibot bench missions: {exc}", file=sys.stderr)
        return 2
    report = run_benchmark(range(args.first_seed, args.first_seed + args.seeds),
                           only=args.only, progress=None if args.json else sys.stderr,
                           model=args.model, arena=options["size"], boxes=options["obstacles"],
                           robots=args.robots)
    print(json.dumps(report, indent=None if args.json else 2) if args.json
          else format_report(report))
    return 0


def register(commands: argparse._SubParsersAction, bench: argparse._SubParsersAction,
             train: argparse._SubParsersAction) -> None:
    p = commands.add_parser("run", help="plan a command and carry it out in the simulator")
    p.add_argument("text", nargs="?", metavar="COMMAND", help="the operator's command")
    p.add_argument("--seed", type=int, default=0, help="world and simulation seed")
    p.add_argument("--world", default=None, metavar="FILE.yaml",
                   help="a world file instead of the seed's generated world")
    add_arena_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--backend", default=None, help="language backend (default: configured)")
    p.add_argument("--plan-json", default=None, metavar="JSON",
                   help='run these task codes without the language model: {"tasks": [...]}')
    p.add_argument("--realtime", type=float, default=None, metavar="FACTOR",
                   help="pace the simulation at FACTOR x real time (default: as fast as it goes)")
    robots_arg(p)
    p.set_defaults(func=cmd_run)
    b = bench.add_parser("missions", help="task and mission success, time, accuracy over seeds")
    b.add_argument("--seeds", type=int, default=20, help="seeds per scenario (default 20)")
    b.add_argument("--first-seed", type=int, default=0)
    b.add_argument("--only", default=None,
                   help="comma-separated scenario names (default: all)")
    b.add_argument("--json", action="store_true")
    b.add_argument("--model", default=None, metavar="ONNX",
                   help="digit model file (default: the packaged multibot/data/digits.onnx)")
    add_arena_args(b)
    robots_arg(b)
    b.set_defaults(func=cmd_bench_missions)
