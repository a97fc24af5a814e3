"""A fleet: the named robots of a site, instances of the competency library's robot types.

A robot's name is its type, optionally followed by its number: ``uav``, ``ugv`` when a site has
one robot of that type, ``uav1`` ... ``uavK`` when it has several (shared/CONTRACT.md, "Sites and
fleets"). ``--fleet uav=K,ugv=M`` asks for such a fleet in a generated world; a world file names
its robots under ``robots``.
"""

from __future__ import annotations

import re

from multibot.domain.errors import ConfigError

ROBOT_TYPES = ("uav", "ugv")
MAX_PER_TYPE = 4  # robots of one type in a generated world (the simulator's one-core budget)
DEFAULT_FLEET = {"uav": 1, "ugv": 1}
_NAME = re.compile(r"([a-z]+)([1-9][0-9]?)?")


def robot_type(name: str) -> str:
    """The type of robot ``name`` (``uav2`` -> ``uav``); the name itself if it has no number."""
    m = _NAME.fullmatch(name)
    return m.group(1) if m else name


def robot_number(name: str) -> int | None:
    """The number of robot ``name`` (``uav2`` -> 2), or None (``uav``)."""
    m = _NAME.fullmatch(name)
    return int(m.group(2)) if m and m.group(2) else None


def fleet_names(counts: dict[str, int]) -> tuple[str, ...]:
    """The robot names of a fleet with ``counts`` robots per type: ``uav`` for one, else
    ``uav1`` ... ``uavK``."""
    out: list[str] = []
    for kind in ROBOT_TYPES:
        n = counts.get(kind, 0)
        out += [kind] if n == 1 else [f"{kind}{i}" for i in range(1, n + 1)]
    return tuple(out)


def parse_fleet(text: str, where: str = "--fleet") -> dict[str, int]:
    """``uav=K,ugv=M`` as counts per type; ConfigError with a one-line message otherwise."""
    counts = dict(DEFAULT_FLEET)
    seen: set[str] = set()
    for part in str(text).split(","):
        kind, eq, value = part.strip().partition("=")
        kind = kind.strip().lower()
        if not eq or kind not in ROBOT_TYPES or kind in seen:
            raise ConfigError(f"{where}: expected uav=K,ugv=M, got {text!r}")
        try:
            n = int(value)
        except ValueError:
            raise ConfigError(f"{where}: {kind}={value.strip()!r} is not a whole number") from None
        if not 1 <= n <= MAX_PER_TYPE:
            raise ConfigError(f"{where}: {kind}={n}: between 1 and {MAX_PER_TYPE} robots of a type")
        counts[kind] = n
        seen.add(kind)
    return counts


def check_robot_name(name: str, where: str = "robots") -> str:
    """``name`` if it is a robot name (a type, or a type and a number 1-99), else ConfigError."""
    m = _NAME.fullmatch(name)
    if m is None or m.group(1) not in ROBOT_TYPES:
        raise ConfigError(f"{where}: {name!r} is not a robot name (uav, ugv, uav1, ugv2, ...)")
    return name
