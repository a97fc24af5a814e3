"""``multibot bench stop``: stop distance and time to standstill of each robot, against the
physical minimum ``v^2 / (2 a_max)`` (multibot/bench/stop.py)."""

from __future__ import annotations

import argparse
import json


def _bench_stop(args: argparse.Namespace) -> int:
    from multibot.bench.stop import format_table, run_benchmark

    rows = run_benchmark()
    print(json.dumps(rows) if args.json else format_table(rows))
    return 0


def register(commands: argparse._SubParsersAction, bench: argparse._SubParsersAction,
             train: argparse._SubParsersAction) -> None:
    b = bench.add_parser("stop", help="how far and how long the robots take to stop")
    b.add_argument("--json", action="store_true", help="the figures as JSON")
    b.set_defaults(func=_bench_stop)
