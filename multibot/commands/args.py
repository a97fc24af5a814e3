"""Range-checked argument types for the command line, and a parser that errs in one line.

Every numeric option of ``multibot`` goes through one of these, so a bad value (``--seed -1``,
``--speed nan``, ``--port 99999``) ends in ``multibot run: error: argument --seed: ...`` and exit
code 2, never in a traceback deeper in the program.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from typing import NoReturn

SEED_MAX = 2**32 - 1  # numpy's and Python's seeds are happy with anything, the worlds are not


class Parser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose errors are one line: ``PROG: error: WHY (see PROG --help)``."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {one_line(message)} (see {self.prog} --help)\n")


def one_line(text: str) -> str:
    """``text`` on one line, control and bidi characters escaped (multibot.domain.textsafe)."""
    from multibot.domain.textsafe import escape_controls

    return escape_controls(" ".join(str(text).split()))


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{one_line(text)[:40]!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{one_line(text)[:40]!r} is not a finite number")
    return value


def _whole(text: str) -> int:
    try:
        return int(text.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{one_line(text)[:40]!r} is not a whole number") from None


def integer(lo: int, hi: int, what: str = "") -> Callable[[str], int]:
    """A whole number in ``lo..hi``."""

    def parse(text: str) -> int:
        if len(text) > 40:
            raise argparse.ArgumentTypeError(f"{one_line(text)[:20]!r}... is too long a number")
        value = _whole(text)
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"{value} is outside {lo}..{hi}"
                                             + (f" ({what})" if what else ""))
        return value

    parse.__name__ = what or "integer"
    return parse


def real(lo: float, hi: float, *, lo_open: bool = False, what: str = "") -> Callable[[str], float]:
    """A finite number in ``lo..hi`` (``lo`` excluded with ``lo_open``)."""

    def parse(text: str) -> float:
        value = _number(text)
        if value < lo or value > hi or (lo_open and value == lo):
            left = "(" if lo_open else "["
            raise argparse.ArgumentTypeError(f"{value:g} is outside {left}{lo:g}, {hi:g}]"
                                             + (f" ({what})" if what else ""))
        return value

    parse.__name__ = what or "number"
    return parse


def text(what: str, max_length: int = 2000) -> Callable[[str], str]:
    """A non-blank string of at most ``max_length`` characters."""

    def parse(value: str) -> str:
        if not value.strip():
            raise argparse.ArgumentTypeError(f"the {what} is empty")
        if len(value) > max_length:
            raise argparse.ArgumentTypeError(f"the {what} is over {max_length} characters")
        return value

    parse.__name__ = what
    return parse


seed = integer(0, SEED_MAX, "a seed")
port = integer(1, 65535, "a TCP port")
speed_factor = real(0.0, 1000.0, lo_open=True, what="times real time")
host = text("host", 255)
