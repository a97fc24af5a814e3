"""The ``multibot`` command line (shared/CONTRACT.md): plan, run, sim, bench, serve, console."""

from __future__ import annotations

import argparse
import importlib
import sys

from multibot.commands import MODULES
from multibot.commands.args import Parser, one_line
from multibot.domain.errors import MultibotError


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="multibot", description=__doc__)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    bench = commands.add_parser("bench", help="benchmarks that print figures").add_subparsers(
        dest="bench", metavar="WHAT", required=True)
    train = commands.add_parser("train", help="reproduce a trained artefact").add_subparsers(
        dest="train", metavar="WHAT", required=True)
    for name in MODULES:
        module = importlib.import_module(f"multibot.commands.{name}")
        module.register(commands, bench, train)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:  # `multibot` alone opens the console
        args = parser.parse_args(["console", *(argv or [])])
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 0
    except (MultibotError, OSError) as exc:  # a bad file, library, model...: one line
        where = " ".join(p for p in ("multibot", args.command, getattr(args, "bench", None),
                                     getattr(args, "train", None)) if p)
        print(f"{where}: error: {one_line(str(exc))}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
