"""Spoken stop / hold / land: the same override words as typed ones, answered without a model.

The voice package's view of the one override list (``multibot.domain.overrides``): a word
added there is heard here too (it enters the language model's corpus).
"""

from __future__ import annotations

from multibot.domain.overrides import FILLER, OVERRIDE_WORDS, Action, override_action


def spoken_override(transcript: str) -> Action | None:
    """``stop``, ``hold`` or ``land`` when the transcript is an override, else None."""
    return override_action(transcript)


def override_phrases() -> list[str]:
    """Every override phrase, bare and after each filler word (for the language model)."""
    return [f"{pre} {word}".strip() for word in OVERRIDE_WORDS for pre in ("", *FILLER)]
