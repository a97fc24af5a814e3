"""Subcommands of the ``multibot`` command line, one module per area.

Each module exposes ``register(commands, bench, train)``: it adds its parsers to the top-level
subparsers and to the ``bench`` and ``train`` groups, each with ``set_defaults(func=...)``; the
function takes the parsed namespace and returns the exit code.
"""

MODULES = ("plan", "nlu", "sim", "perception", "run", "ui", "voice")
