"""``multibot console`` (also ``multibot`` alone) and ``multibot serve``: the operator interfaces.

``console`` opens the prompt on the embedded defaults and, unless ``--no-web``, serves the
dashboard from the same session on 127.0.0.1:8765 and prints where. ``serve`` runs only the
dashboard. Off loopback both need a token (``--token`` or ``MULTIBOT_TOKEN``; one is made up and
printed when neither is given).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

from multibot.commands import check_robots, robots_arg
from multibot.commands.args import host, port, seed, speed_factor
from multibot.commands.world_args import add_arena_args, world_from_args, world_label

if TYPE_CHECKING:  # the session imports the simulator and the robot layer: only when run
    from multibot.ui.session import Session

DEFAULT_PORT = 8765
HISTORY = Path.home() / ".local" / "state" / "multibot" / "history"


def _session_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--seed", type=seed, default=0, help="world seed (default 0)")
    p.add_argument("--world", default=None, metavar="FILE.yaml",
                   help="a world file instead of the seed's generated world")
    add_arena_args(p)
    p.add_argument("--speed", type=speed_factor, default=1.0, metavar="N",
                   help="simulator speed: N times real time (default 1)")
    p.add_argument("--backend", default=None, help="language backend (default: embedded)")
    p.add_argument("--results", default="results/trials.jsonl",
                   help="trial results file, JSON Lines (default results/trials.jsonl)")
    robots_arg(p)


def _web_args(p: argparse.ArgumentParser, port_default: int = DEFAULT_PORT) -> None:
    p.add_argument("--host", type=host,
                   default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    p.add_argument("--port", type=port, default=port_default, help=f"port (default {DEFAULT_PORT})")
    p.add_argument("--token", default=os.environ.get("MULTIBOT_TOKEN"),
                   help="access token every request must carry (required off loopback; "
                        "default $MULTIBOT_TOKEN, else made up)")


def register(commands: argparse._SubParsersAction, bench: argparse._SubParsersAction,
             train: argparse._SubParsersAction) -> None:
    console = commands.add_parser("console", help="the interactive operator console")
    _session_args(console)
    _web_args(console)
    console.add_argument("--no-web", action="store_true", help="do not serve the dashboard")
    console.set_defaults(func=run_console)

    serve = commands.add_parser("serve", help="the web dashboard")
    _session_args(serve)
    _web_args(serve)
    serve.set_defaults(func=run_serve)


def _fail(message: str) -> NoReturn:
    """One line on standard error, exit code 2."""
    from multibot.commands.args import one_line

    print(f"multibot: error: {one_line(message)}", file=sys.stderr)
    raise SystemExit(2)


def _token(args: argparse.Namespace) -> str | None:
    """The token to serve with, checked before anything starts (an empty or short one is
    refused; off loopback one is made up when none is given)."""
    from multibot.ui.auth import TokenError, check_token

    try:
        return check_token(args.token, args.host)
    except TokenError as exc:
        _fail(f"{exc} (--token or MULTIBOT_TOKEN)")


def _session(args: argparse.Namespace) -> Session:
    from multibot.domain.errors import ConfigError
    from multibot.ui.session import Session

    check_robots(args.robots)

    try:
        world = world_from_args(args)
    except ConfigError as exc:
        _fail(f"{exc}")
    from multibot.domain.errors import MultibotError

    try:  # a robot backend whose robots do not answer: one line, no traceback
        return Session(seed=args.seed, realtime_factor=args.speed, backend=args.backend,
                       results_path=args.results, world=world, world_label=world_label(args),
                       robots=args.robots)
    except MultibotError as exc:
        _fail(f"{exc}")


def run_console(args: argparse.Namespace) -> int:
    from multibot.ui.console import Console
    from multibot.ui.server import WebServer

    token = None if args.no_web else _token(args)
    session = _session(args).start()
    web = None
    try:
        if not args.no_web:
            try:
                web = WebServer(session, args.host, args.port, token=token).start()
            except (OSError, TimeoutError) as exc:
                print(f"multibot: dashboard not started ({exc}); the console runs without it",
                      file=sys.stderr)
        console = Console(session, web_url=web.url if web else None)
        if sys.stdin.isatty() and sys.stdout.isatty():
            return console.run_interactive(history_path=HISTORY)
        return console.run_lines(sys.stdin)
    finally:
        if web is not None:
            web.stop()
        session.close()


def run_serve(args: argparse.Namespace) -> int:
    from multibot.ui.auth import is_loopback_bind
    from multibot.ui.server import WebServer

    token = _token(args)
    session = _session(args).start()
    try:
        web = WebServer(session, args.host, args.port, token=token)
        print(f"MultiBotGPT dashboard: {web.url}", flush=True)
        if not is_loopback_bind(args.host):
            print(f"(listening on {args.host}:{args.port}, off loopback; every request needs "
                  "the token)", flush=True)
        if web.token and not args.token:
            print("(a token was made up for this run: it is in the address above)", flush=True)
        web.run()
    except KeyboardInterrupt:
        pass
    finally:
        session.close()
    return 0
