"""One spoken command for an operator interface: record, transcribe, classify.

The console's ``voice`` word and the dashboard's push-to-talk both end here: the transcript,
the decoder's confidence, whether it is an override (stop / hold / land: acted on at once,
never sent to the language model) and whether it is confident enough to run without asking.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from multibot.voice.audio import Audio
from multibot.voice.overrides import spoken_override
from multibot.voice.recognizer import shared_recognizer
from multibot.voice.sources import RECORD_SECONDS, AudioSource, default_source

CONFIRM_BELOW = 0.8  # calibrated P(right plan) under which the operator confirms (docs/voice.md)
# ... and any word heard below this posterior also asks (the rule before the calibration): the
# calibrated score alone let most wrong plans of the frozen sets run unasked (docs/voice.md).
WORD_FLOOR = 0.3


def runs_unasked(confidence: float, lowest_posterior: float) -> bool:
    """A transcript whose plan runs without the operator's confirmation."""
    return confidence >= CONFIRM_BELOW and lowest_posterior >= WORD_FLOOR


@dataclass(frozen=True)
class Heard:
    text: str
    confidence: float
    override: str | None  # "stop", "hold", "land" or None
    lowest_posterior: float = 1.0  # of any word heard

    @property
    def confident(self) -> bool:
        return runs_unasked(self.confidence, self.lowest_posterior)

    def to_dict(self) -> dict[str, Any]:
        return {"transcript": self.text, "confidence": round(self.confidence, 3),
                "override": self.override, "confident": self.confident}


def hear(audio: Audio) -> Heard:
    """Transcribe one recording with the process's shared library-model recogniser."""
    heard = shared_recognizer().transcribe(audio)
    return Heard(heard.text, heard.confidence, spoken_override(heard.text),
                 heard.lowest_posterior)


def listen(source: AudioSource | None = None, seconds: float | None = None,
           say: Callable[[str], None] | None = None) -> Heard:
    """Record from ``source`` (default: ``$MULTIBOT_VOICE_INPUT`` or the microphone), then
    ``hear``. ``say`` is told when recording starts and what was heard."""
    source = source or default_source()
    if say:
        say(f"Listening ({source.name}, {seconds or RECORD_SECONDS:g} s)...")
    heard = hear(source.record(seconds or RECORD_SECONDS))
    if say:
        say(f"Heard: {heard.text or '(nothing)'} (confidence {heard.confidence:.2f})")
    return heard
