"""The shared landmark library: digit landmarks the robots have found (paper §2.2.2, Figure 9C).

The UAV's search writes here, the UGV's ``goToNum`` reads from here. Positions come from
detection + ``pixel_to_floor`` only, never from the world file. A digit seen several times keeps
a confidence-weighted running mean of its sightings, so later (closer, steadier) looks refine it.
Thread-safe: the detection worker, the dispatcher and a UI may use one library at once.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass

DIGITS = tuple(range(1, 10))  # the digits a landmark sign can carry
STICKER_SIZE = 0.8  # [m] side of a square landmark sign (sticker) on the floor


@dataclass(frozen=True)
class Landmark:
    number: int
    x: float  # [m] arena frame
    y: float  # [m]
    source: str  # who found it, e.g. "uav"
    sightings: int = 1
    weight: float = 1.0  # sum of the sightings' weights

    def to_dict(self) -> dict[str, float | int | str]:
        return {"number": self.number, "x": round(self.x, 3), "y": round(self.y, 3),
                "source": self.source, "sightings": self.sightings}


class LandmarkLibrary:
    """Thread-safe map digit -> :class:`Landmark`."""

    def __init__(self, on_change: Callable[[Landmark], None] | None = None) -> None:
        self._lock = threading.Lock()
        self._items: dict[int, Landmark] = {}
        self._on_change = on_change

    def add(self, number: int, x: float, y: float, source: str, weight: float = 1.0,
            replace: bool = False) -> Landmark:
        """Record a sighting of ``number`` at (``x``, ``y``) [m]; returns the stored landmark.

        With ``replace`` the new sighting overrides what was stored (an operator's correction);
        otherwise it is merged as a weighted mean with the earlier sightings.
        """
        if int(number) != number or int(number) not in DIGITS:
            raise ValueError(f"landmark number must be a digit 1-9, got {number!r}")
        if weight <= 0:
            raise ValueError(f"sighting weight must be positive, got {weight!r}")
        number = int(number)
        with self._lock:
            old = self._items.get(number)
            if old is None or replace:
                new = Landmark(number, float(x), float(y), source, 1, float(weight))
            else:
                w = old.weight + weight
                new = Landmark(number, (old.x * old.weight + x * weight) / w,
                               (old.y * old.weight + y * weight) / w, old.source,
                               old.sightings + 1, w)
            self._items[number] = new
        if self._on_change is not None:
            self._on_change(new)
        return new

    def get(self, number: int) -> Landmark | None:
        with self._lock:
            return self._items.get(int(number))

    def __contains__(self, number: object) -> bool:
        with self._lock:
            return number in self._items

    def all(self) -> list[Landmark]:
        """Every known landmark, by number."""
        with self._lock:
            return [self._items[k] for k in sorted(self._items)]

    def remove(self, number: int) -> Landmark | None:
        """Forget ``number`` (a sighting that a second look did not confirm)."""
        with self._lock:
            return self._items.pop(int(number), None)

    def clear(self) -> None:
        with self._lock:
            self._items.clear()

    def to_dict(self) -> dict[str, dict[str, float | int | str]]:
        return {str(lm.number): lm.to_dict() for lm in self.all()}
