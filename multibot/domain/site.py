"""The site the robots work in: a square arena, origin at its centre (shared/CONTRACT.md).

The site, not the competency library, decides the arena: the library describes what the robots
can do, the site where. Whoever opens the robots (a simulated world, a real site's configuration)
passes its :class:`Site` to the robot layer, which sizes the geofence, the UGV's map and its
planner from it, and to the language side (``CompetencyLibrary.for_site``), which checks and
describes coordinates against it.

Sizes are bounded, ``SIZE_MIN`` .. ``SIZE_MAX`` metres a side. The upper bound is what one robot
layer on a 2-core machine carries: the UGV's map at 0.1 m is ``(size / 0.1)^2`` cells, ~60 bytes
of state each (log-odds, hit sums, likelihood field, costmap distances), so 200 m is ~240 MB and
its world generation a few seconds; a plan across it explores up to 4 million cells, and the
UAV's lawn-mower search of it flies ~3 km. Beyond that a real site would want a tiled map. The
lower bound leaves room for the default robot starts and a sticker between the walls.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from multibot.domain.errors import ConfigError

SIZE_MIN = 4.0  # [m] smallest arena side accepted
SIZE_MAX = 200.0  # [m] largest arena side accepted
DEFAULT_SIZE = 20.0  # [m] the paper's arena (Figure 8a)
DEFAULT_MARGIN = 0.3  # [m] keep-out band inside the walls for goal points


def check_size(size: object, where: str = "arena.size") -> float:
    """``size`` [m] as a float if it is a finite number within the bounds, else ConfigError
    with a one-line message naming ``where``."""
    value = math.nan
    if not isinstance(size, bool) and isinstance(size, int | float):
        try:
            value = float(size)
        except OverflowError:  # an integer too large for a float
            pass
    if not math.isfinite(value):
        raise ConfigError(f"{where}: expected a finite number of metres, got {str(size)[:40]}")
    if not SIZE_MIN <= value <= SIZE_MAX:
        raise ConfigError(f"{where}: {value:g} m is outside {SIZE_MIN:g}-{SIZE_MAX:g} m "
                          "(a side of the square arena)")
    return value


@dataclass(frozen=True)
class Site:
    """A square arena of side ``size`` [m], origin at its centre, x east, y north; goal points
    keep ``margin`` [m] from the walls."""

    size: float = DEFAULT_SIZE
    margin: float = DEFAULT_MARGIN

    def __post_init__(self) -> None:
        object.__setattr__(self, "size", check_size(self.size))
        if not (math.isfinite(self.margin) and 0.0 <= self.margin < self.size / 4):
            raise ConfigError(f"site margin: {self.margin!r} m must lie in 0-{self.size / 4:g} m")

    @property
    def half(self) -> float:
        """Half the side [m]: the walls are at |x| = |y| = half."""
        return self.size / 2

    @property
    def half_extent(self) -> float:
        """Largest |x| or |y| a goal point may have [m] (the geofence)."""
        return self.half - self.margin

    def contains(self, x: float, y: float) -> bool:
        """Whether (x, y) [m] lies within the geofence."""
        h = self.half_extent
        return -h <= x <= h and -h <= y <= h
