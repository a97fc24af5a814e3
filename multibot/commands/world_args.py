"""The world options shared by ``sim``, ``run``, ``console``, ``serve`` and ``bench missions``
(shared/CONTRACT.md, "Sites and fleets"): ``--arena SIZE``, ``--boxes MIN,MAX`` and
``--fleet uav=K,ugv=M`` for generated worlds, ``--world FILE.yaml`` instead of one."""

from __future__ import annotations

import argparse
from typing import Any

from multibot.domain.errors import ConfigError
from multibot.domain.fleet import parse_fleet


def _boxes(text: str) -> tuple[int, int]:
    try:
        lo, hi = (int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected MIN,MAX (two whole numbers), got {text!r}") from None
    return lo, hi


def add_arena_args(p: argparse.ArgumentParser) -> None:
    """``--arena SIZE`` and ``--boxes MIN,MAX`` (generated worlds)."""
    p.add_argument("--arena", type=float, default=None, metavar="SIZE",
                   help="generated world: side of the square arena in m (default 20)")
    p.add_argument("--boxes", type=_boxes, default=None, metavar="MIN,MAX",
                   help="generated world: box count (default: 6-10 per 20 m x 20 m)")
    p.add_argument("--fleet", default=None, metavar="uav=K,ugv=M",
                   help="generated world: robots per type, named uav1..uavK, ugv1..ugvM "
                        "(default: one of each, named uav and ugv)")


def generated_options(args: argparse.Namespace) -> dict[str, Any]:
    """``generate_world`` keywords from ``--arena``/``--boxes``, checked (ConfigError)."""
    from multibot.domain.site import check_size
    from multibot.sim.world import DEFAULT_ARENA
    from multibot.sim.worldgen import check_boxes

    size = check_size(args.arena, "--arena") if args.arena is not None else DEFAULT_ARENA
    boxes = check_boxes(args.boxes, size) if args.boxes is not None else None
    fleet = getattr(args, "fleet", None)
    return {"size": size, "obstacles": boxes,
            "fleet": parse_fleet(fleet) if fleet is not None else None}


def world_from_args(args: argparse.Namespace) -> Any:
    """The world ``--world`` names, or the one ``--seed``, ``--arena``, ``--boxes`` generate.
    Every problem is a ConfigError with a one-line message."""
    from multibot.sim.world import load_world
    from multibot.sim.worldgen import generate_world

    if getattr(args, "world", None):
        if args.arena is not None or args.boxes is not None or \
                getattr(args, "fleet", None) is not None:
            raise ConfigError("--arena, --boxes and --fleet are for generated worlds, not with "
                              "--world (a world file names its robots under robots:)")
        return load_world(args.world)
    options = generated_options(args)
    try:
        return generate_world(args.seed, **options)
    except (RuntimeError, ValueError) as exc:
        raise ConfigError(str(exc)) from None


def world_label(args: argparse.Namespace) -> str:
    """How the operator interfaces name the world: the file, or the seed (and size)."""
    if getattr(args, "world", None):
        return str(args.world)
    return f"seed {args.seed}" + (f", {args.arena:g} m arena" if args.arena is not None else "")
