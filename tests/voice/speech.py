"""Spoken test recordings, made at test time with espeak-ng and sox (never committed)."""

import shutil
from pathlib import Path

import pytest

from multibot.bench.voice import speak

needs_tools = pytest.mark.skipif(
    shutil.which("espeak-ng") is None or shutil.which("sox") is None,
    reason="espeak-ng / sox missing: scripts/install-voice-tools.sh could not install them")


def spoken(folder: Path, text: str, voice: str = "en-us", speed: int = 160,
           silence_after: float = 0.0) -> Path:
    """``text`` said by espeak-ng into ``folder`` as a 16 kHz WAV (cached by name)."""
    name = "".join(c if c.isalnum() else "_" for c in f"{voice}_{speed}_{text}")[:120]
    path = folder / f"{name}_{silence_after:g}.wav"
    if not path.exists():
        speak(text, voice, speed, path)
        if silence_after:
            import subprocess

            padded = path.with_suffix(".pad.wav")
            subprocess.run(["sox", str(path), str(padded), "pad", "0", str(silence_after)],
                           check=True, capture_output=True)
            padded.replace(path)
    return path
