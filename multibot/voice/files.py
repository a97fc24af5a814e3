"""A recording file to a transcript: what ``multibot plan --audio`` and ``run --audio`` do."""

from __future__ import annotations

from pathlib import Path

from multibot.voice.audio import load_wav
from multibot.voice.recognizer import LanguageModel, Recognizer, Transcript


def transcribe_file(path: str | Path, model: LanguageModel = "library") -> Transcript:
    """Transcribe a WAV file offline. ``AudioError`` (a bad, missing or non-WAV file) or
    ``RecognizerError`` (no pocketsphinx), both with a one-line message."""
    audio = load_wav(path)  # first: a bad file is said before the recogniser loads
    return Recognizer(model).transcribe(audio)
