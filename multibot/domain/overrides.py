"""Operator overrides: the words that stop, hold or land the robots at once, typed or spoken.

The one list for every interface (console, dashboard, voice, the dispatcher): an override is
answered before any language model sees the command, and acts on the robots at once.
"""

from __future__ import annotations

import re
from typing import Literal

Action = Literal["stop", "hold", "land"]

OVERRIDE_WORDS: dict[str, Action] = {
    "stop": "stop", "halt": "stop", "abort": "stop", "cancel": "stop", "emergency stop": "stop",
    "stop all": "stop", "hold": "hold", "wait": "hold", "pause": "hold", "land": "land",
    "land now": "land",
}
_ROBOT = re.compile(r"[a-z]+[0-9]*")
FILLER = ("please", "all", "robots", "robot", "everyone")  # leading words that do not matter


def robot_override(text: str) -> tuple[Action, str] | None:
    """(action, robot) if ``text`` is an override for one robot (``stop uav2``, ``land uav``),
    else None; whether that robot exists is the caller's to check."""
    words = text.lower().strip(" .!").split()
    if len(words) == 2 and words[0] in OVERRIDE_WORDS and _ROBOT.fullmatch(words[1]) and \
            words[1] not in FILLER:
        return OVERRIDE_WORDS[words[0]], words[1]
    return None


def override_action(text: str) -> Action | None:
    """``stop``, ``hold`` or ``land`` if ``text`` is an operator override, else None."""
    words = text.lower().strip(" .!").split()
    while words and words[0] in FILLER:
        words = words[1:]
    return OVERRIDE_WORDS.get(" ".join(words))
