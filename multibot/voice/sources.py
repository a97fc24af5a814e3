"""Where a spoken command comes from: the default microphone, or a WAV file in its place.

``default_source()`` reads ``$MULTIBOT_VOICE_INPUT`` first: a WAV file there is "recorded"
instead of the microphone (tests, a machine without one, a recording made elsewhere). The
microphone is read through ``sounddevice`` (PortAudio), which pocketsphinx depends on; where
there is none, ``record`` raises ``NoMicrophone`` with a message that says what to do.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Protocol

import numpy as np

from multibot.voice.audio import SAMPLE_RATE, Audio, AudioError, load_wav

INPUT_ENV = "MULTIBOT_VOICE_INPUT"
RECORD_SECONDS = 4.0  # [s] one spoken command


class NoMicrophone(AudioError):
    """No input device (or no PortAudio) on this machine."""


class AudioSource(Protocol):
    name: str

    def record(self, seconds: float = RECORD_SECONDS) -> Audio:
        """One utterance."""
        ...


class WavSource:
    """A WAV file read in place of the microphone (every ``record`` returns it)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.name = f"file {self.path}"

    def record(self, seconds: float = RECORD_SECONDS) -> Audio:
        return load_wav(self.path)


class MicrophoneSource:
    """The default input device, recorded for a fixed time at 16 kHz mono."""

    name = "default microphone"

    def record(self, seconds: float = RECORD_SECONDS) -> Audio:
        hint = f"set {INPUT_ENV}=FILE.wav to use a recording instead"
        try:
            import sounddevice as sd
        except (ImportError, OSError) as exc:  # OSError: PortAudio library not found
            raise NoMicrophone(f"no microphone: {exc}; {hint}") from None
        try:
            sd.query_devices(kind="input")
            data = sd.rec(int(seconds * SAMPLE_RATE), samplerate=SAMPLE_RATE, channels=1,
                          dtype="int16")
            sd.wait()
        except (sd.PortAudioError, ValueError) as exc:
            raise NoMicrophone(f"no microphone found ({exc}); {hint}") from None
        return Audio(np.asarray(data, dtype=np.int16).reshape(-1))


def default_source() -> AudioSource:
    """``$MULTIBOT_VOICE_INPUT`` (a WAV file) when set, else the microphone."""
    path = os.environ.get(INPUT_ENV)
    return WavSource(path) if path else MicrophoneSource()
