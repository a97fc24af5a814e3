"""Spoken stop / hold / land: the same override words as typed ones, answered without a model.

The one place the voice package reads the override list from; it points at the list the
typed path uses (``multibot.ui.mission``), so a word added there is heard here too.
"""

from __future__ import annotations

from multibot.ui.mission import OVERRIDES, override_action

PREFIXES = ("please", "all", "robots", "robot", "everyone")  # override_action drops these


def spoken_override(transcript: str) -> str | None:
    """``stop``, ``hold`` or ``land`` when the transcript is an override, else None."""
    return override_action(transcript)


def override_phrases() -> list[str]:
    """Every override phrase, bare and after each prefix (for the language model's corpus)."""
    return [f"{pre} {word}".strip() for word in OVERRIDES for pre in ("", *PREFIXES)]
