"""``multibot run`` and ``multibot bench missions`` (shared/CONTRACT.md).

    multibot run "COMMAND" --seed N --json     plan (language path), execute on the robots
                                              (``--robots NAME``, default the simulator),
                                              print one JSON object
    multibot run --plan-json '{"tasks":[...]}'  execute given task codes, no language model
    multibot run --audio FILE.wav --seed N    transcribe a spoken command offline, then as above
    multibot bench missions [--seeds N]        the six tasks and 2-/3-step missions over seeds
                            [--arena SIZE]    ... on generated worlds of that size

Headless and faster than real time unless ``--realtime FACTOR``. Without ``--json`` a readable
log with the operator messages of the paper's Table 1. A run is a session of the audit log
(multibot/audit.py): the command, the backend's replies, the plan, every robot-layer event.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING, Any

from multibot.commands import check_robots, robots_arg
from multibot.commands.args import SEED_MAX, integer, seed, speed_factor
from multibot.commands.world_args import add_arena_args, generated_options, world_from_args
from multibot.domain.errors import ConfigError
from multibot.domain.tasks import Plan, Task
from multibot.domain.textsafe import escape_controls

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


def _plan(args: argparse.Namespace, world: Any, audit: Any) -> Plan:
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
        plan = planner.plan(args.text)
        for raw in getattr(planner, "last_replies", None) or []:
            audit.record("reply", backend=getattr(planner.backend, "name", args.backend),
                         command=args.text, reply=raw)
        return plan
    finally:
        planner.close()


def _log_event(event: MissionEvent) -> None:
    from multibot.robots.events import TaskFinished, TaskStarted

    if not event.message:
        return
    message = escape_controls(event.message)
    if isinstance(event, TaskStarted):
        print(f"  > {message}", flush=True)
    elif isinstance(event, TaskFinished):
        print(f"  < {message}", flush=True)
    else:
        print(f"MultiBotGPT: {message}", flush=True)


def _heard(args: argparse.Namespace) -> dict[str, Any] | None:
    """Transcribe ``--audio`` into ``args.text``; None (after one line on stderr) on failure."""
    from multibot.domain.errors import MultibotError
    from multibot.voice.files import transcribe_file

    if args.text or args.plan_json is not None:
        print("multibot run: --audio takes the place of a COMMAND or --plan-json",
              file=sys.stderr)
        return None
    try:
        heard = transcribe_file(args.audio)
    except MultibotError as exc:
        print(f"multibot run: error: {exc}", file=sys.stderr)
        return None
    if not heard.text:
        print(f"multibot run: error: nothing was recognised in {args.audio}", file=sys.stderr)
        return None
    args.text = heard.text
    if not args.json:
        print(f"Heard: {heard.text or '(nothing)'} (confidence {heard.confidence:.2f})")
    return {"transcript": heard.text, "confidence": round(heard.confidence, 3)}


def cmd_run(args: argparse.Namespace) -> int:
    from multibot.app.mission import run_plan

    extra: dict[str, Any] = {}
    if args.audio is not None:
        heard = _heard(args)
        if heard is None:
            return 2
        extra = heard
    check_robots(args.robots)  # an unknown name: one line, before any planning
    if args.text is not None and not args.text.strip():
        print("multibot run: error: the command is empty", file=sys.stderr)
        return 2
    if args.text is not None and args.plan_json is not None:
        print("multibot run: error: give a COMMAND or --plan-json, not both", file=sys.stderr)
        return 2
    if args.text is None and args.plan_json is None:
        print('multibot run: error: give a command, e.g. multibot run "UAV take off"',
              file=sys.stderr)
        return 2
    try:
        world = world_from_args(args)
    except ConfigError as exc:
        print(f"multibot run: error: {exc}", file=sys.stderr)
        return 2
    from multibot.audit import AuditLog

    audit = AuditLog(label="run")
    audit.record("session", command="run", seed=args.seed, backend=args.backend,
                 world=args.world, arena=world.size)
    audit.record("command", text=args.text, plan_json=args.plan_json, source="command line")
    plan = _plan(args, world, audit)
    audit.record("plan", plan=plan.to_dict())
    if not args.json:
        print(f"Mission: {escape_controls(args.text or args.plan_json)}")

    def on_event(event: MissionEvent) -> None:
        audit.record(str(event.kind), text=event.message, robot=event.robot, task=event.task,
                     data=event.data())
        if not args.json:
            _log_event(event)

    if args.robots == "ros2":  # its own runner: --config, --record, detection beside the loop
        outcome = _run_ros2(args, world, plan, on_event)
        if outcome is None:
            audit.close()
            return 2
    elif args.record:
        print("multibot run: error: --record needs --robots ros2", file=sys.stderr)
        audit.close()
        return 2
    else:
        outcome = run_plan(plan, world, seed=args.seed, robots=args.robots, on_event=on_event,
                           realtime_factor=args.realtime)
    audit.record("outcome", **outcome.to_dict())
    audit.close()
    if args.json:
        print(json.dumps({**outcome.to_dict(), **extra}))
    else:
        for name, p in outcome.final.items():
            print(f"  {name}: x={p['x']:.2f} y={p['y']:.2f} z={p['z']:.2f} yaw={p['yaw']:.2f}")
        print(f"  {'success' if outcome.success else 'failure'} in {outcome.sim_seconds:.1f} s "
              f"of simulated time ({outcome.wall_seconds:.2f} s wall)")
    return 0 if outcome.success else 1


def _run_ros2(args: argparse.Namespace, world: Any, plan: Plan, on_event: Any) -> Any:
    try:
        from multibot.ros.config import Ros2Settings
        from multibot.ros.mission import run_over_ros
    except ImportError as exc:
        print(f"multibot run: error: --robots ros2 needs the [ros] extra ({exc.name} is "
              "missing)", file=sys.stderr)
        return None
    try:
        settings = Ros2Settings.load(args.config)
    except ConfigError as exc:
        print(f"multibot run: error: {exc}", file=sys.stderr)
        return None
    outcome = run_over_ros(plan, settings=settings, on_event=on_event, record=args.record,
                           robots=[r.name for r in world.robots])
    if not args.json and not outcome.results and outcome.reason:
        print(f"MultiBotGPT: {outcome.reason}")  # the robots were not there: nothing ran
    return outcome


def cmd_bench_missions(args: argparse.Namespace) -> int:
    from multibot.bench.missions import format_report, run_benchmark

    check_robots(args.robots)
    if args.first_seed + args.seeds - 1 > SEED_MAX:
        print(f"multibot bench missions: error: the seeds pass {SEED_MAX}", file=sys.stderr)
        return 2
    try:
        options = generated_options(args)
    except ConfigError as exc:
        print(f"multibot bench missions: error: {exc}", file=sys.stderr)
        return 2
    fleet = options["fleet"]
    if fleet is not None and min(fleet.values()) < 2:
        print("multibot bench missions: error: --fleet: the fleet scenarios need at least two "
              "robots of each type (uav=2,ugv=2)", file=sys.stderr)
        return 2
    if args.robots == "ros2":  # a served simulator per run: multibot/ros/bench.py
        if args.arena is not None or args.boxes is not None:
            print("multibot bench missions: error: --robots ros2 serves the default arena "
                  "(--fleet only; no --arena / --boxes yet)", file=sys.stderr)
            return 2
        try:
            from multibot.ros.bench import run_benchmark as run_ros2
        except ImportError as exc:
            print(f"multibot bench missions: --robots ros2 needs the [ros] extra ({exc.name} is "
                  "missing)", file=sys.stderr)
            return 2
        report = run_ros2(range(args.first_seed, args.first_seed + args.seeds), only=args.only,
                          rtf=args.rtf, progress=None if args.json else sys.stderr,
                          fleet=fleet)
        print(json.dumps(report) if args.json else format_report(report))
        return 0
    report = run_benchmark(range(args.first_seed, args.first_seed + args.seeds),
                           only=args.only, progress=None if args.json else sys.stderr,
                           model=args.model, arena=options["size"], boxes=options["obstacles"],
                           robots=args.robots, fleet=fleet)
    print(json.dumps(report, indent=None if args.json else 2) if args.json
          else format_report(report))
    return 0


def register(commands: argparse._SubParsersAction, bench: argparse._SubParsersAction,
             train: argparse._SubParsersAction) -> None:
    p = commands.add_parser("run", help="plan a command and carry it out in the simulator")
    p.add_argument("text", nargs="?", metavar="COMMAND", help="the operator's command")
    p.add_argument("--seed", type=seed, default=0, help="world and simulation seed")
    p.add_argument("--world", default=None, metavar="FILE.yaml",
                   help="a world file instead of the seed's generated world")
    add_arena_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--backend", default=None, help="language backend (default: configured)")
    p.add_argument("--plan-json", default=None, metavar="JSON",
                   help='run these task codes without the language model: {"tasks": [...]}')
    p.add_argument("--audio", default=None, metavar="FILE.wav",
                   help="a spoken command: transcribed offline (multibot[voice]), then planned")
    p.add_argument("--realtime", type=speed_factor, default=None, metavar="FACTOR",
                   help="pace the simulation at FACTOR x real time (default: as fast as it goes)")
    robots_arg(p)
    p.add_argument("--config", default=None, metavar="FILE.yaml",
                   help="configuration file (robots.ros2: topics, QoS, MAVLink URL)")
    p.add_argument("--record", default=None, metavar="FILE.mcap",
                   help="with --robots ros2: record every topic and the mission events "
                        "as a rosbag2 bag")
    p.set_defaults(func=cmd_run)
    b = bench.add_parser("missions", help="task and mission success, time, accuracy over seeds")
    b.add_argument("--seeds", type=integer(1, 100_000, "seeds"),
                   default=20, help="seeds per scenario (default 20)")
    b.add_argument("--first-seed", type=seed, default=0)
    b.add_argument("--only", default=None,
                   help="comma-separated scenario names (default: all)")
    b.add_argument("--json", action="store_true")
    b.add_argument("--model", default=None, metavar="ONNX",
                   help="digit model file (default: the packaged multibot/data/digits.onnx)")
    add_arena_args(b)
    robots_arg(b)
    b.add_argument("--rtf", type=float, default=4.0, metavar="R",
                   help="with --robots ros2: the served simulator's real-time factor "
                        "(a `multibot sim --serve` per run)")
    b.set_defaults(func=cmd_bench_missions)
