"""``multibot plan`` and ``multibot prompt`` (shared/CONTRACT.md).

    multibot plan "COMMAND"            a readable plan, or the refusal (exit code 1)
    multibot plan "COMMAND" --json     {"tasks": [...]} or {"tasks": [], "error": "why"}
    multibot plan --jsonl < FILE       one such object per input line, in order, whatever happens
    multibot plan --audio FILE.wav     transcribe a recording offline, then plan the words
                                       (--json adds "transcript" and "confidence")
    multibot prompt                    the rule text sent to the model (Figure 4)

``--backend NAME`` picks the language backend (default: ``core/config.py``); ``--config PATH``
a configuration file. With ``--json`` and ``--jsonl`` the exit code is 0 whenever the object was
written, refusal or not.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any, TextIO

from multibot.domain.errors import MultibotError
from multibot.domain.tasks import Plan
from multibot.domain.textsafe import escape_controls


def _error_line(reason: str) -> str:
    return json.dumps(Plan(error=reason).to_dict())


def _make_planner(args: argparse.Namespace, **kwargs: Any) -> Any:
    from multibot.core.config import load_config
    from multibot.core.planner import Planner, make_planner
    from multibot.domain.competency import load_library

    config = load_config(args.config)
    library = load_library(args.library) if args.library else None
    if getattr(args, "fleet", None):
        library = _with_fleet(library, args.fleet)
    planner: Planner = make_planner(args.backend, library, config=config, **kwargs)
    return planner


def _with_fleet(library: Any, fleet: str) -> Any:
    """``library`` (default: the packaged one) for a site with the fleet ``uav=K,ugv=M``."""
    from multibot.domain.competency import default_library
    from multibot.domain.fleet import fleet_names, parse_fleet

    return (library or default_library()).for_fleet(fleet_names(parse_fleet(fleet)))


def format_plan(command: str, plan: Plan) -> str:
    """The plan for a person: numbered tasks, or the refusal and its reason."""
    command = escape_controls(command)
    if not plan.ok:
        return f"Refused: {command}\n  reason: {escape_controls(str(plan.error))}"
    lines = [f"Plan for: {command}"]
    for i, task in enumerate(plan.tasks, 1):
        lines.append(f"  {i}. {escape_controls(str(task))}")
    return "\n".join(lines)


def run_jsonl(args: argparse.Namespace, stdin: TextIO, stdout: TextIO) -> int:
    """One JSON object per input line, flushed as it is written; never a missing line."""
    planner, startup_error = None, None
    try:
        planner = _make_planner(args)
        planner.memory_turns = 0  # the lines are independent commands
    except MultibotError as exc:
        startup_error = f"language backend failed: {exc}"
    except Exception as exc:  # noqa: BLE001 - still one line per input line
        startup_error = f"language backend failed: {type(exc).__name__}: {exc}"
    try:
        for raw in stdin:
            line = raw.rstrip("\r\n")
            if planner is None:
                out = _error_line(startup_error or "no planner")
            else:
                try:
                    planner.reset()
                    out = json.dumps(planner.plan(line).to_dict())
                except Exception as exc:  # noqa: BLE001 - plan() should not raise; be sure
                    out = _error_line(f"internal error: {type(exc).__name__}: {exc}")
            stdout.write(out + "\n")
            stdout.flush()
    finally:
        if planner is not None:
            planner.close()
    return 0


def _transcribe(args: argparse.Namespace, prog: str) -> tuple[str | None, dict[str, Any]]:
    """The transcript of ``--audio`` and what ``--json`` adds; (None, {}) after saying why it
    failed on one line of standard error."""
    from multibot.voice.files import transcribe_file

    try:
        heard = transcribe_file(args.audio)
    except MultibotError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return None, {}
    return heard.text, {"transcript": heard.text, "confidence": round(heard.confidence, 3)}


def cmd_plan(args: argparse.Namespace) -> int:
    extra: dict[str, Any] = {}
    if args.audio is not None:
        if args.text or args.jsonl:
            print("multibot plan: --audio takes the place of a typed COMMAND", file=sys.stderr)
            return 2
        transcript, extra = _transcribe(args, "multibot plan")
        if transcript is None:
            return 2
        if not args.json:
            print(f"Heard: {transcript or '(nothing)'} (confidence {extra['confidence']:.2f})")
        args.text = [transcript] if transcript else []
        if not transcript:
            plan = Plan(error="nothing was recognised in the recording")
            if args.json:
                print(json.dumps({**plan.to_dict(), **extra}))
                return 0
            print(format_plan("(nothing heard)", plan))
            return 1
    if args.jsonl:
        if args.text:
            print("multibot plan: --jsonl reads the commands from standard input", file=sys.stderr)
            return 2
        if hasattr(sys.stdin, "reconfigure"):
            sys.stdin.reconfigure(errors="replace")  # a bad byte is one bad command, not a crash
        return run_jsonl(args, sys.stdin, sys.stdout)
    if not args.text:
        print('multibot plan: give a command, e.g. multibot plan "UAV take off"', file=sys.stderr)
        return 2
    command = " ".join(args.text)
    try:
        planner = _make_planner(args)
    except MultibotError as exc:
        plan = Plan(error=f"language backend failed: {exc}")
    except Exception as exc:  # noqa: BLE001 - a broken backend module: still a refusal
        plan = Plan(error=f"language backend failed: {type(exc).__name__}: {exc}")
    else:
        try:
            plan = planner.plan(command)
        finally:
            planner.close()
    if args.json:
        print(json.dumps({**plan.to_dict(), **extra}))
        return 0
    print(format_plan(command, plan))
    return 0 if plan.ok else 1


def cmd_prompt(args: argparse.Namespace) -> int:
    from multibot.core.rules import few_shot_messages, rule_text
    from multibot.domain.competency import default_library, load_library

    library = load_library(args.library) if args.library else default_library()
    if args.fleet:
        try:
            library = _with_fleet(library, args.fleet)
        except MultibotError as exc:
            print(f"multibot prompt: error: {exc}", file=sys.stderr)
            return 2
    if args.json:
        messages = [{"role": "system", "content": rule_text(library)}]
        print(json.dumps(messages, indent=1))
    elif args.few_shot:
        print(rule_text(library, examples=False))
        for m in few_shot_messages(library):
            print(f"\n[{m.role}] {m.content}")
    else:
        print(rule_text(library))
    return 0


def _common(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--library", metavar="YAML", help="a competency library file "
                        "(default: the packaged one)")


def register(commands: argparse._SubParsersAction, bench: argparse._SubParsersAction,
             train: argparse._SubParsersAction) -> None:
    p = commands.add_parser("plan", help="plan a command: task codes or a refusal",
                            description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("text", nargs="*", metavar="COMMAND", help="the operator's command")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--json", action="store_true", help="print the plan as one JSON object")
    mode.add_argument("--jsonl", action="store_true",
                      help="read one command per line on stdin, write one JSON object per line")
    p.add_argument("--fleet", default=None, metavar="uav=K,ugv=M",
                   help="plan for a site with this fleet (robots uav1..uavK, ugv1..ugvM)")
    p.add_argument("--backend", metavar="NAME", help="language backend (local, openai, "
                   "similarity, ...); default from the configuration")
    p.add_argument("--config", metavar="PATH", help="configuration file (core/config.py)")
    p.add_argument("--audio", metavar="FILE.wav", default=None,
                   help="a spoken command: transcribed offline (multibot[voice]), then planned")
    _common(p)
    p.set_defaults(func=cmd_plan)

    q = commands.add_parser("prompt", help="print the rule text sent to the language model")
    group = q.add_mutually_exclusive_group()
    group.add_argument("--json", action="store_true", help="as a chat message list")
    group.add_argument("--few-shot", action="store_true",
                       help="with the examples as chat turns (the local backend's few_shot)")
    _common(q)
    q.add_argument("--fleet", default=None, metavar="uav=K,ugv=M",
                   help="the rule text for a site with this fleet (robots uav1..uavK, ...)")
    q.set_defaults(func=cmd_prompt)
