"""Subcommands of the ``multibot`` command line, one module per area.

Each module exposes ``register(commands, bench, train)``: it adds its parsers to the top-level
subparsers and to the ``bench`` and ``train`` groups, each with ``set_defaults(func=...)``; the
function takes the parsed namespace and returns the exit code.
"""

from __future__ import annotations

import argparse

MODULES = ("plan", "nlu", "llm", "sim", "perception", "run", "ui", "safety", "voice")


def robots_arg(parser: argparse.ArgumentParser) -> None:
    """The ``--robots NAME`` option: which robot backend to drive (``multibot.app.robots``)."""
    parser.add_argument("--robots", default="sim", metavar="NAME",
                        help="robot backend: sim (built-in simulator, default) or another "
                             "registered one")


def check_robots(name: str) -> None:
    """Exit with one line naming the registered backends when ``name`` is not one of them."""
    from multibot.app.robots import robot_backend_names

    if name not in robot_backend_names():
        import sys

        print(f"multibot: error: unknown robot backend {name[:40]!r}; registered: "
              f"{', '.join(robot_backend_names())}", file=sys.stderr)
        raise SystemExit(2)
